// Configuration: every kind of broken robot or camera_info file is refused with a
// ConfigError naming the file and the dotted key; good files read into typed structs.
#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::ConfigError;

const char* const kRobot = R"(robot:
  name: testbot
  footprint_m: [[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], [0.25, -0.22]]
  max_speed_mps: 0.4
  max_turn_rate_dps: 90
  max_accel_mps2: 0.5
camera:
  calibration: cam.yaml
  chain:
    - {theta_deg: 0, d_m: 0.90, a_m: 0.05, alpha_deg: 0}
    - {joint: pan, theta_deg: 0, d_m: 0.30, a_m: 0.00, alpha_deg: -90}
    - {joint: tilt, theta_deg: -90, d_m: 0.00, a_m: 0.04, alpha_deg: 0}
  optical_axes: ["-z", "-x", "+y"]
  joints_deg: {pan: 0, tilt: 20}
  joint_limits_deg: {pan: [-90, 90], tilt: [-10, 60]}
projection:
  max_range_m: 6.0
lidar:
  pose: {x_m: 0.15, y_m: 0.0, z_m: 0.25, yaw_deg: 0}
  range_max_m: 6.0
  beams: 360
)";

const char* const kCamera = R"(image_width: 640
image_height: 480
camera_name: testcam
camera_matrix:
  rows: 3
  cols: 3
  data: [530.0, 0.0, 320.0, 0.0, 531.0, 240.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.1, 0.05, 0.001, -0.001, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [530, 0, 320, 0, 0, 531, 240, 0, 0, 0, 1, 0]
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "fixture text has no '" << from << "'";
    return text;
  }
  return text.replace(pos, from.size(), to);
}

/// One broken-file case: edit the robot or the camera text, expect that file and key.
struct BrokenCase {
  std::string name;
  bool edit_camera;  ///< false: edit the robot file
  std::string from;
  std::string to;
  std::string key;       ///< expected ConfigError::key()
  std::string fragment;  ///< expected in what()
};

class BrokenFile : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenFile, IsRefusedNamingFileAndKey) {
  const BrokenCase& c = GetParam();
  TempDir dir;
  const std::string robot =
      dir.write("robot.yaml", c.edit_camera ? std::string(kRobot) : replaced(kRobot, c.from, c.to));
  const std::string camera =
      dir.write("cam.yaml", c.edit_camera ? replaced(kCamera, c.from, c.to) : std::string(kCamera));
  try {
    (void)core::loadRobotConfig(robot);
    FAIL() << c.name << ": accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    const std::string& file = c.edit_camera ? camera : robot;
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_EQ(e.key(), c.key) << what;
    EXPECT_NE(what.find(file), std::string::npos) << what;
    if (!c.key.empty()) {
      EXPECT_NE(what.find(c.key), std::string::npos) << what;
    }
    EXPECT_NE(what.find(c.fragment), std::string::npos) << what;
  }
}

const std::vector<BrokenCase> kBroken{
    // Missing keys.
    {"missing_name", false, "  name: testbot\n", "", "robot.name", "missing"},
    {"missing_footprint", false,
     "  footprint_m: [[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], "
     "[0.25, -0.22]]\n",
     "", "robot.footprint_m", "missing"},
    {"missing_calibration", false, "  calibration: cam.yaml\n", "", "camera.calibration",
     "missing"},
    {"missing_chain", false, "  chain:\n", "  chainz:\n", "camera.chain", "missing"},
    {"missing_dh_value", false, "d_m: 0.30, ", "", "camera.chain[1].d_m", "missing"},
    {"missing_optical_axes", false, "  optical_axes: [\"-z\", \"-x\", \"+y\"]\n", "",
     "camera.optical_axes", "missing"},
    {"missing_robot_section", false, "robot:\n  name", "robo:\n  name", "robot", "missing"},
    {"missing_image_width", true, "image_width: 640\n", "", "image_width", "missing"},
    {"missing_camera_matrix_data", true,
     "  data: [530.0, 0.0, 320.0, 0.0, 531.0, 240.0, 0.0, "
     "0.0, 1.0]\n",
     "", "camera_matrix.data", "missing"},
    {"missing_distortion_model", true, "distortion_model: plumb_bob\n", "", "distortion_model",
     "missing"},
    {"missing_lidar_value", false, "  beams: 360\n", "  beams:\n", "lidar.beams", "missing"},
    // Wrong types.
    {"speed_is_text", false, "max_speed_mps: 0.4", "max_speed_mps: fast", "robot.max_speed_mps",
     "number"},
    {"speed_is_list", false, "max_speed_mps: 0.4", "max_speed_mps: [0.4]", "robot.max_speed_mps",
     "number"},
    {"footprint_is_number", false,
     "footprint_m: [[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], "
     "[0.25, -0.22]]",
     "footprint_m: 3", "robot.footprint_m", "list"},
    {"vertex_is_text", false, "[-0.25, 0.22]", "[-0.25, wide]", "robot.footprint_m[1][1]",
     "number"},
    {"chain_is_map", false, "  chain:\n    - {theta_deg: 0, d_m: 0.90, a_m: 0.05, alpha_deg: 0}",
     "  chain: {theta_deg: 0, d_m: 0.90, a_m: 0.05, alpha_deg: 0}\n  unused:\n    - {theta_deg: 0}",
     "camera.chain", "list"},
    {"theta_is_text", false, "theta_deg: -90", "theta_deg: minus ninety",
     "camera.chain[2].theta_deg", "number"},
    {"width_is_fraction", true, "image_width: 640", "image_width: 640.5", "image_width", "integer"},
    {"beams_is_text", false, "beams: 360", "beams: many", "lidar.beams", "integer"},
    {"joint_default_is_text", false, "tilt: 20}", "tilt: down}", "camera.joints_deg.tilt",
     "number"},
    {"calibration_is_list", false, "calibration: cam.yaml", "calibration: [cam.yaml]",
     "camera.calibration", "text"},
    {"distortion_value_is_bool", true, "data: [-0.1,", "data: [true,",
     "distortion_coefficients.data[0]", "number"},
    // Non-finite values.
    {"speed_nan", false, "max_speed_mps: 0.4", "max_speed_mps: .nan", "robot.max_speed_mps",
     "finite"},
    {"d_inf", false, "d_m: 0.90", "d_m: .inf", "camera.chain[0].d_m", "finite"},
    {"fx_nan", true, "data: [530.0,", "data: [.nan,", "camera_matrix.data[0]", "finite"},
    {"vertex_inf", false, "[0.25, -0.22]]", "[0.25, -.inf]]", "robot.footprint_m[3][1]", "finite"},
    // Out of range.
    {"speed_negative", false, "max_speed_mps: 0.4", "max_speed_mps: -0.4", "robot.max_speed_mps",
     "> 0"},
    {"turn_rate_zero", false, "max_turn_rate_dps: 90", "max_turn_rate_dps: 0",
     "robot.max_turn_rate_dps", "> 0"},
    {"accel_negative", false, "max_accel_mps2: 0.5", "max_accel_mps2: -1", "robot.max_accel_mps2",
     "> 0"},
    {"footprint_two_vertices", false,
     "[[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], [0.25, -0.22]]",
     "[[0.25, 0.22], [-0.25, 0.22]]", "robot.footprint_m", "at least 3"},
    {"footprint_collinear", false, "[[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], [0.25, -0.22]]",
     "[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]", "robot.footprint_m", "area"},
    {"footprint_self_crossing", false,
     "[[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], [0.25, -0.22]]",
     "[[0.25, 0.22], [-0.25, -0.22], [-0.25, 0.22], [0.25, -0.22]]", "robot.footprint_m", "cross"},
    {"vertex_three_numbers", false, "[-0.25, 0.22]", "[-0.25, 0.22, 1.0]", "robot.footprint_m[1]",
     "2 numbers"},
    {"max_range_zero", false, "max_range_m: 6.0", "max_range_m: 0", "projection.max_range_m",
     "> 0"},
    {"lidar_range_negative", false, "range_max_m: 6.0", "range_max_m: -6", "lidar.range_max_m",
     "> 0"},
    {"beams_zero", false, "beams: 360", "beams: 0", "lidar.beams", "> 0"},
    {"limits_min_above_max", false, "tilt: [-10, 60]", "tilt: [60, -10]",
     "camera.joint_limits_deg.tilt", "greater than max"},
    {"limits_one_value", false, "tilt: [-10, 60]", "tilt: [-10]", "camera.joint_limits_deg.tilt",
     "[min, max]"},
    {"default_outside_limits", false, "tilt: 20}", "tilt: 75}", "camera.joints_deg.tilt",
     "outside the joint limits"},
    {"missing_joint_defaults", false, "  joints_deg: {pan: 0, tilt: 20}\n", "", "camera.joints_deg",
     "missing"},
    {"missing_one_joint_default", false, "{pan: 0, tilt: 20}", "{pan: 0}", "camera.joints_deg.tilt",
     "missing"},
    {"missing_one_joint_limit", false, ", tilt: [-10, 60]}", "}", "camera.joint_limits_deg.tilt",
     "missing"},
    {"chain_empty", false, "  chain:\n", "  chain: []\n  old_chain:\n", "camera.chain",
     "at least one"},
    {"duplicate_joint", false, "joint: tilt", "joint: pan", "camera.chain[2].joint", "twice"},
    {"optical_axes_bad_name", false, "[\"-z\", \"-x\", \"+y\"]", "[\"-z\", \"-x\", \"+w\"]",
     "camera.optical_axes", "+w"},
    {"optical_axes_left_handed", false, "[\"-z\", \"-x\", \"+y\"]", "[\"-z\", \"-x\", \"-y\"]",
     "camera.optical_axes", "right-handed"},
    {"optical_axes_two", false, "[\"-z\", \"-x\", \"+y\"]", "[\"-z\", \"-x\"]",
     "camera.optical_axes", "3 signed axes"},
    // Unknown joint names.
    {"unknown_joint_default", false, "joints_deg: {pan: 0, tilt: 20}",
     "joints_deg: {pan: 0, tilt: 20, zoom: 2}", "camera.joints_deg.zoom", "unknown joint 'zoom'"},
    {"unknown_joint_limit", false, "joint_limits_deg: {pan: [-90, 90],",
     "joint_limits_deg: {roll: [-5, 5], pan: [-90, 90],", "camera.joint_limits_deg.roll",
     "unknown joint 'roll'"},
    // Wrong matrix sizes.
    {"camera_matrix_2x3", true,
     "  rows: 3\n  cols: 3\n  data: [530.0, 0.0, 320.0, 0.0, 531.0, 240.0, 0.0, 0.0, 1.0]",
     "  rows: 2\n  cols: 3\n  data: [530.0, 0.0, 320.0, 0.0, 531.0, 240.0]", "camera_matrix",
     "3x3"},
    {"camera_matrix_short_data", true, "0.0, 0.0, 1.0]\ndistortion", "0.0, 0.0]\ndistortion",
     "camera_matrix.data", "8 values"},
    {"distortion_1x4", true, "  cols: 5\n  data: [-0.1, 0.05, 0.001, -0.001, 0.0]",
     "  cols: 4\n  data: [-0.1, 0.05, 0.001, -0.001]", "distortion_coefficients", "1x5"},
    {"distortion_rows_cols_mismatch", true, "  cols: 5\n  data: [-0.1, 0.05, 0.001, -0.001, 0.0]",
     "  cols: 5\n  data: [-0.1, 0.05, 0.001, -0.001, 0.0, 0.0, 0.0, 0.0]",
     "distortion_coefficients.data", "8 values"},
    {"projection_matrix_3x3", true,
     "  cols: 4\n  data: [530, 0, 320, 0, 0, 531, 240, 0, 0, 0, 1, 0]",
     "  cols: 3\n  data: [530, 0, 320, 0, 531, 240, 0, 0, 1]", "projection_matrix", "3x4"},
    {"camera_matrix_bottom_row", true, "0.0, 0.0, 1.0]\ndistortion", "0.0, 0.0, 2.0]\ndistortion",
     "camera_matrix", "[fx 0 cx; 0 fy cy; 0 0 1]"},
    // Unsupported distortion model.
    {"equidistant_model", true, "distortion_model: plumb_bob", "distortion_model: equidistant",
     "distortion_model", "unsupported distortion model 'equidistant'"},
    // Image size and focal lengths.
    {"width_zero", true, "image_width: 640", "image_width: 0", "image_width", "> 0"},
    {"height_negative", true, "image_height: 480", "image_height: -480", "image_height", "> 0"},
    {"fx_zero", true, "data: [530.0,", "data: [0.0,", "camera_matrix.data[0]", "fx must be > 0"},
    {"fy_negative", true, "0.0, 531.0, 240.0", "0.0, -531.0, 240.0", "camera_matrix.data[4]",
     "fy must be > 0"},
    // Missing calibration file.
    {"calibration_file_missing", false, "calibration: cam.yaml", "calibration: nowhere.yaml",
     "camera.calibration", "does not exist"},
    // YAML syntax errors (the message gives the line).
    {"robot_syntax_error", false, "  max_speed_mps: 0.4\n", "  max_speed_mps: [0.4\n", "", "line"},
    {"camera_syntax_error", true, "camera_name: testcam\n", "camera_name: test: cam\n", "", "line"},
    // Empty files and wrong top level.
    {"robot_empty", false, std::string(kRobot), "", "", "empty"},
    {"robot_only_comments", false, std::string(kRobot), "# nothing here\n", "", "empty"},
    {"camera_empty", true, std::string(kCamera), "", "", "empty"},
    {"robot_top_level_list", false, std::string(kRobot), "- a\n- b\n", "", "map"},
    // Keys given twice (yaml-cpp would read the first and drop the second without a word).
    {"robot_duplicate_key", false, "  max_speed_mps: 0.4\n",
     "  max_speed_mps: 0.4\n  max_speed_mps: 3.0\n", "robot.max_speed_mps", "given twice"},
    {"robot_duplicate_section", false, "projection:\n",
     "projection: {max_range_m: 9}\nprojection:\n", "projection", "given twice (line "},
    {"robot_duplicate_in_flow_map", false, "pose: {x_m: 0.15,", "pose: {x_m: 0.15, x_m: 0.2,",
     "lidar.pose.x_m", "given twice"},
    {"camera_duplicate_key", true, "camera_name: testcam\n",
     "camera_name: testcam\ncamera_name: other\n", "camera_name", "given twice"},
    {"camera_duplicate_in_matrix", true, "  rows: 1\n", "  rows: 1\n  rows: 5\n",
     "distortion_coefficients.rows", "given twice"},
    // Unknown keys (a misspelt or invented limit must not be ignored).
    {"robot_unknown_top_key", false, "projection:\n",
     "extension_section: {anything: 1}\nprojection:\n", "extension_section", "unknown key"},
    {"robot_unknown_robot_key", false, "  max_speed_mps: 0.4\n",
     "  max_speed_mps: 0.4\n  max_reverse_speed_mps: 0.1\n", "robot.max_reverse_speed_mps",
     "unknown key (known here: name, footprint_m,"},
    {"robot_unknown_camera_key", false, "  calibration: cam.yaml\n",
     "  calibration: cam.yaml\n  calibraton: other.yaml\n", "camera.calibraton", "unknown key"},
    {"robot_unknown_chain_key", false, "{theta_deg: 0, d_m: 0.90,",
     "{theta_deg: 0, d_mm: 1, d_m: 0.90,", "camera.chain[0].d_mm", "unknown key"},
    {"robot_unknown_lidar_key", false, "  beams: 360\n", "  beams: 360\n  fov_deg: 270\n",
     "lidar.fov_deg", "unknown key"},
    {"robot_unknown_pose_key", false, "yaw_deg: 0}", "yaw_deg: 0, pitch_deg: 3}",
     "lidar.pose.pitch_deg", "unknown key"},
    {"robot_unknown_projection_key", false, "  max_range_m: 6.0\n",
     "  max_range_m: 6.0\n  min_range_m: 0.5\n", "projection.min_range_m", "unknown key"},
    {"camera_unknown_key", true, "camera_name: testcam\n", "camera_name: testcam\nlens: wide\n",
     "lens", "unknown key"},
    {"camera_unknown_matrix_key", true, "  rows: 3\n  cols: 4\n",
     "  rows: 3\n  cols: 4\n  step: 1\n", "projection_matrix.step", "unknown key"},
};

void PrintTo(const BrokenCase& c, std::ostream* os) {
  *os << c.name;
}

INSTANTIATE_TEST_SUITE_P(Config, BrokenFile, ::testing::ValuesIn(kBroken),
                         [](const auto& test_param) { return test_param.param.name; });

TEST(Config, SyntaxErrorGivesTheLineNumber) {
  TempDir dir;
  const std::string robot = dir.write(
      "robot.yaml", replaced(kRobot, "  max_speed_mps: 0.4\n", "  max_speed_mps: [0.4\n"));
  dir.write("cam.yaml", kCamera);
  try {
    (void)core::loadRobotConfig(robot);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    // The unclosed list on line 4 is reported where the parser gives up (line 5 or later).
    const std::string what = e.what();
    EXPECT_NE(what.find("YAML syntax error at line "), std::string::npos) << what;
  }
}

TEST(Config, MissingRobotFile) {
  try {
    (void)core::loadRobotConfig("/nonexistent/robot.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/robot.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(Config, GoodFileReadsIntoTypedStructs) {
  TempDir dir;
  const std::string robot = dir.write("robot.yaml", kRobot);
  dir.write("cam.yaml", kCamera);
  const core::RobotConfig cfg = core::loadRobotConfig(robot);
  EXPECT_EQ(cfg.name, "testbot");
  ASSERT_EQ(cfg.footprint_m.size(), 4u);
  EXPECT_DOUBLE_EQ(cfg.footprint_m[1].x(), -0.25);
  EXPECT_DOUBLE_EQ(cfg.max_turn_rate_dps, 90.0);
  EXPECT_EQ(cfg.calibration_file, dir.path() + "/cam.yaml");
  EXPECT_EQ(cfg.camera.width_px, 640);
  EXPECT_DOUBLE_EQ(cfg.camera.fy, 531.0);
  EXPECT_DOUBLE_EQ(cfg.camera.distortion[2], 0.001);
  ASSERT_EQ(cfg.chain.size(), 3u);
  EXPECT_FALSE(cfg.chain[0].joint.has_value());
  EXPECT_EQ(cfg.chain[2].joint.value(), "tilt");
  EXPECT_DOUBLE_EQ(cfg.chain[2].theta_deg, -90.0);
  EXPECT_EQ(cfg.optical_axes[0], "-z");
  EXPECT_DOUBLE_EQ(cfg.joints_deg.at("tilt"), 20.0);
  EXPECT_DOUBLE_EQ(cfg.joint_limits_deg.at("pan").first, -90.0);
  EXPECT_DOUBLE_EQ(cfg.lidar.x_m, 0.15);
  EXPECT_EQ(cfg.lidar.beams, 360);
}

TEST(Config, EveryKeyOfTheRobotFileShapeIsRequired) {
  // docs/CONTRACT.md §Configuration errors: a file with a missing key is refused. Remove each key
  // in turn.
  const std::vector<std::pair<std::string, std::string>> keys{
      {"  max_speed_mps: 0.4\n", "robot.max_speed_mps"},
      {"  max_turn_rate_dps: 90\n", "robot.max_turn_rate_dps"},
      {"  max_accel_mps2: 0.5\n", "robot.max_accel_mps2"},
      {"  joint_limits_deg: {pan: [-90, 90], tilt: [-10, 60]}\n", "camera.joint_limits_deg"},
      {"projection:\n  max_range_m: 6.0\n", "projection"},
      {"  max_range_m: 6.0\n", "projection.max_range_m"},
      {"  pose: {x_m: 0.15, y_m: 0.0, z_m: 0.25, yaw_deg: 0}\n", "lidar.pose"},
      {"x_m: 0.15, ", "lidar.pose.x_m"},
      {", yaw_deg: 0", "lidar.pose.yaw_deg"},
      {"  range_max_m: 6.0\n", "lidar.range_max_m"},
      {"  beams: 360\n", "lidar.beams"},
      {"theta_deg: 0, d_m: 0.90", "camera.chain[0].theta_deg"},
      {"a_m: 0.04, ", "camera.chain[2].a_m"},
      {", alpha_deg: -90", "camera.chain[1].alpha_deg"},
  };
  for (const auto& [text, key] : keys) {
    TempDir dir;
    std::string robot_text = replaced(kRobot, text, "");
    if (key == "projection.max_range_m") {
      robot_text = replaced(robot_text, "projection:\n", "projection:\n  other: 1\n");
    }
    const std::string robot = dir.write("robot.yaml", robot_text);
    dir.write("cam.yaml", kCamera);
    try {
      (void)core::loadRobotConfig(robot);
      ADD_FAILURE() << key << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
    }
  }
  TempDir dir;
  dir.write("cam.yaml", replaced(kCamera, "camera_name: testcam\n", ""));
  try {
    (void)core::loadRobotConfig(dir.write("robot.yaml", kRobot));
    ADD_FAILURE() << "camera_name: accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera_name") << e.what();
  }
}

TEST(Config, FixedRowsAndClockwiseFootprint) {
  // A row without `joint` is fixed; a clockwise footprint is stored counter-clockwise.
  // (Unknown keys, once ignored, are refused: see the BrokenFile cases robot_unknown_*.)
  std::string text =
      replaced(kRobot, "[[0.25, 0.22], [-0.25, 0.22], [-0.25, -0.22], [0.25, -0.22]]",
               "[[0.25, -0.22], [-0.25, -0.22], [-0.25, 0.22], [0.25, 0.22]]");
  TempDir dir;
  const std::string robot = dir.write("robot.yaml", text);
  dir.write("cam.yaml", kCamera);
  const core::RobotConfig cfg = core::loadRobotConfig(robot);
  EXPECT_FALSE(cfg.chain[0].joint.has_value());
  double area = 0.0;
  for (size_t i = 0, j = cfg.footprint_m.size() - 1; i < cfg.footprint_m.size(); j = i++) {
    area += cfg.footprint_m[j].x() * cfg.footprint_m[i].y() -
            cfg.footprint_m[i].x() * cfg.footprint_m[j].y();
  }
  EXPECT_NEAR(area, 2.0 * 0.5 * 0.44, 1e-12);
}

TEST(Config, CalibrationPathMayBeAbsolute) {
  TempDir dir;
  TempDir other;
  const std::string cam = other.write("camera_info.yaml", kCamera);
  const std::string robot =
      dir.write("robot.yaml", replaced(kRobot, "calibration: cam.yaml", "calibration: " + cam));
  EXPECT_EQ(core::loadRobotConfig(robot).calibration_file, cam);
}

TEST(Config, CameraInfoAcceptsColumnDistortionAndNoOptionalMatrices) {
  TempDir dir;
  std::string text = replaced(kCamera, "  rows: 1\n  cols: 5", "  rows: 5\n  cols: 1");
  text = text.substr(0, text.find("rectification_matrix"));
  const core::CameraIntrinsics k = core::loadCameraInfo(dir.write("c.yaml", text));
  EXPECT_DOUBLE_EQ(k.distortion[0], -0.1);
  EXPECT_EQ(k.camera_name, "testcam");
}

TEST(Config, ClampJoints) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile("webot.yaml"));
  const core::JointValues c = cfg.clampJoints({{"tilt", 80.0}, {"pan", -100.0}});
  EXPECT_DOUBLE_EQ(c.at("tilt"), 60.0);
  EXPECT_DOUBLE_EQ(c.at("pan"), -90.0);
  EXPECT_DOUBLE_EQ(cfg.clampJoints({{"tilt", std::nan("")}}).at("tilt"), 20.0);
  EXPECT_THROW(cfg.clampJoints({{"zoom", 1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace clickgo::test
