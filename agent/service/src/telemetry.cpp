#include "telemetry.hpp"

namespace clickgo::service::detail {

transport::Scan scanMessage(const agent::LidarScan& scan, double stamp_s, core::Pose2D odom_pose) {
  transport::Scan s;
  s.stamp_s = stamp_s;
  s.range_max_m = scan.range_max_m;
  s.sensor_pose = scan.sensor_pose;
  s.odom_pose = odom_pose;
  s.ranges_m = scan.ranges_m;
  s.angles_rad.resize(scan.ranges_m.size());
  for (std::size_t i = 0; i < s.angles_rad.size(); ++i) {
    s.angles_rad[i] = static_cast<float>(scan.angle_rad(i));
  }
  return s;
}

transport::VideoFrame frameMessage(const agent::CameraFrame& frame, double stamp_s,
                                   core::Pose2D odom_pose) {
  transport::VideoFrame v;
  v.frame_id = frame.frame_id;
  v.stamp_s = stamp_s;
  v.width_px = frame.bgr.cols;
  v.height_px = frame.bgr.rows;
  v.joints_deg = frame.joints_deg;
  v.odom_pose = odom_pose;
  return v;
}

}  // namespace clickgo::service::detail
