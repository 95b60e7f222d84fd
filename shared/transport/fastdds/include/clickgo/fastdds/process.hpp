#pragma once
/// @file process.hpp
/// @brief What every Fast DDS user of the process needs once, before its first participant
/// (ClickGo's transport and the ROS 2 drivers alike). No Fast DDS header here.

namespace clickgo::fastdds {

/// @brief Once per process, from any thread: Fast DDS's own log goes to stderr (errors only;
/// CLICKGO_DDS_LOG=warning or =info shows more), the XML profiles are loaded (so
/// SKIP_DEFAULT_XML is honoured), then intra-process delivery is switched off (Fast DDS 2.9
/// can deadlock when two participants of one process deliver to each other; nothing in
/// ClickGo relies on it).
void prepareProcess();

}  // namespace clickgo::fastdds
