# cmake -DFILE=<generated .cxx> -P bound_sequences.cmake
# fastddsgen 2.3 deserialises a sequence of strings with `m_x.resize(sequence_size)` straight
# from the wire, ignoring the IDL bound: a 33-byte sample declaring 2^31 capabilities made the
# receiver allocate 6 GB (tests/fuzz/fuzz_messages). Every such resize gets a bound first: no
# string sequence of idl/ holds more than 16 (robots.idl, telemetry.idl), so 4096 refuses only
# garbage, and the sample is dropped (BadParamException, caught by the transport's
# SafePubSubType). Sequences of other types go through Fast CDR, which checks the buffer.
file(READ "${FILE}" text)
string(REGEX REPLACE
  "([ ]*)(m_[A-Za-z0-9_]+)\\.resize\\(sequence_size\\);"
  "\\1if (sequence_size > 4096) { throw eprosima::fastcdr::exception::BadParamException(\"a sequence over its bound\"); }\n\\1\\2.resize(sequence_size);"
  bounded "${text}")
if(NOT bounded STREQUAL text)
  file(WRITE "${FILE}" "${bounded}")
endif()
