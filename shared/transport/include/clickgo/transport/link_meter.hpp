#pragma once
/// @file link_meter.hpp
/// @brief The console's side of link reporting: what video arrived over the last second
/// (frames, bytes, the frame ids it spans, the delay from capture to arrival and its spread),
/// turned into a LinkReport (messages.hpp) about once a second.

#include <cstdint>
#include <optional>
#include <vector>

#include "clickgo/transport/messages.hpp"

namespace clickgo::transport {

class LinkMeter {
 public:
  explicit LinkMeter(double period_s = 1.0);

  /// @brief A video sample arrived. capture_stamp_s is on the robot's clock, arrival_s on
  /// this one's; offset_s (robot clock minus this clock, from the heartbeats) when known.
  void onFrame(std::uint64_t frame_id, std::size_t bytes, double capture_stamp_s, double arrival_s,
               std::optional<double> offset_s);
  /// @brief The report of the window that ends now, once a period has passed since the
  /// last one (nullopt before). rtt_s < 0 when unknown. A keyframe request goes in at once:
  /// it does not wait for the period.
  std::optional<LinkReport> report(double now_s, double rtt_s, bool keyframe_request);

 private:
  struct Arrival {
    std::uint64_t frame_id;
    std::size_t bytes;
    double delay_ms;  ///< < 0 when the offset was unknown
  };
  double period_s_;
  std::optional<double> window_start_s_;
  std::vector<Arrival> window_;
  std::uint64_t seq_ = 0;
};

}  // namespace clickgo::transport
