#pragma once
/// @file shown_frame.hpp
/// @brief A decoded video frame with its metadata, as handed from the bridge to the GUI.

#include <QImage>
#include <QMetaType>

#include "clickgo/transport/messages.hpp"

namespace clickgo::console {

/// @brief A decoded frame. `meta.data` is emptied after decoding.
struct ShownFrame {
  transport::VideoFrame meta;
  QImage image;
  double receive_s = 0.0;  ///< console clock when the sample arrived
  double decoded_s = 0.0;  ///< console clock when decoding finished
  std::size_t bytes = 0;   ///< encoded bytes of the samples decoded with this one (bitrate)
};

}  // namespace clickgo::console

Q_DECLARE_METATYPE(clickgo::console::ShownFrame)
Q_DECLARE_METATYPE(clickgo::transport::RobotAnnouncement)
Q_DECLARE_METATYPE(clickgo::transport::RobotDescription)
Q_DECLARE_METATYPE(clickgo::transport::Odometry)
Q_DECLARE_METATYPE(clickgo::transport::Scan)
Q_DECLARE_METATYPE(clickgo::transport::NavStatus)
Q_DECLARE_METATYPE(clickgo::transport::Path)
Q_DECLARE_METATYPE(clickgo::transport::CmdGoal)
Q_DECLARE_METATYPE(clickgo::transport::CmdVelocity)
Q_DECLARE_METATYPE(clickgo::transport::CmdControl)

namespace clickgo::console {
/// @brief Registers the metatypes above for queued connections (idempotent).
void registerConsoleMetaTypes();
}  // namespace clickgo::console
