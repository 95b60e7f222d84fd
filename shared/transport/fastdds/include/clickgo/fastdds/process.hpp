#pragma once
/// @file process.hpp
/// @brief What every Fast DDS user of the process needs once, before its first participant
/// (ClickGo's transport and the ROS 2 drivers alike). No Fast DDS header here.

#include <string>

namespace clickgo::fastdds {

/// @brief Once per process, from any thread: Fast DDS's own log goes to stderr (errors only;
/// CLICKGO_DDS_LOG=warning or =info shows more), the XML profiles are loaded (so
/// SKIP_DEFAULT_XML is honoured), then intra-process delivery is switched off (Fast DDS 2.9
/// can deadlock when two participants of one process deliver to each other; nothing in
/// ClickGo relies on it).
void prepareProcess();

/// @brief Fast DDS errors whose message contains `fragment` are not printed until as many
/// forgetFastDdsError(fragment) calls: for a failure ClickGo causes on purpose (the transport's
/// client-only TCP nodes, see shared/transport/src/wan_qos.cpp). Thread-safe.
void expectFastDdsError(const std::string& fragment);
void forgetFastDdsError(const std::string& fragment);

}  // namespace clickgo::fastdds
