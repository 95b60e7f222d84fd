<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS library settings for processes that hold an agent and a client participant
     together (tests/agent, clickgo-agent-probe): intra-process delivery off. Fast DDS 2.9
     can deadlock when two participants of one process deliver to each other intra-process
     (the writer-liveliness thread against reader creation); with it off they talk over
     shared memory like separate processes. Loaded through FASTRTPS_DEFAULT_PROFILES_FILE. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
</dds>
