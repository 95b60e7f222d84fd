// clickgo-calibrate as a process: refusals (exit 2, naming the image or option), skipped
// pictures, warnings, --show, --json and the output streams.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "board_render.hpp"
#include "calibrate_test_util.hpp"
#include "calibration.hpp"
#include "clickgo/core/robot_config.hpp"

namespace clickgo::test {
namespace {

const tools::BoardSpec kBoard{9, 6, 0.03};
const std::string kBoardArgs = "--board 9x6 --square-m 0.03";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class CalibrateCli : public ::testing::Test {
 protected:
  static const BoardRenderer& webot() {
    static const BoardRenderer renderer(presetCamera("webot_camera.yaml"));
    return renderer;
  }
  std::vector<std::string> goodViews(int count, const std::string& prefix = "view") const {
    return writeViews(dir_, webot(), kBoard, webot().variedPoses(kBoard, count), 0.0, prefix);
  }
  /// A picture of the right size with no board in it.
  std::string blank(const std::string& name) const {
    const std::string path = dir_.file(name);
    cv::imwrite(path, cv::Mat(480, 640, CV_8U, cv::Scalar(110)));
    return path;
  }
  std::string out(const std::string& name) const { return " --out '" + dir_.file(name) + "'"; }

  TempDir dir_;
};

TEST_F(CalibrateCli, NoImagesIsRefused) {
  const RunResult r = runCalibrate(dir_, kBoardArgs);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "no images given")) << r.err;
  EXPECT_TRUE(contains(r.err, "10-20 pictures")) << r.err;
}

TEST_F(CalibrateCli, MissingFilesAreNamed) {
  std::vector<std::string> images = goodViews(2);
  images.push_back(dir_.file("nothere.png"));
  images.push_back(dir_.path());
  const RunResult r = runCalibrate(dir_, kBoardArgs, images);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, dir_.file("nothere.png") + " does not exist")) << r.err;
  EXPECT_TRUE(contains(r.err, dir_.path() + " is not a file")) << r.err;
  EXPECT_FALSE(contains(r.err, images[0])) << r.err;
}

TEST_F(CalibrateCli, AFileThatIsNotAPictureIsNamed) {
  std::vector<std::string> images = goodViews(3);
  const std::string notes = dir_.file("notes.png");
  std::ofstream(notes) << "not a picture\n";
  images.insert(images.begin() + 1, notes);
  const RunResult r = runCalibrate(dir_, kBoardArgs + out("camera.yaml"), images);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, notes + " cannot be read as an image")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("camera.yaml")));
}

TEST_F(CalibrateCli, PicturesOfDifferentSizesAreNamed) {
  std::vector<std::string> images = goodViews(3);
  cv::Mat small;
  cv::resize(cv::imread(images[1]), small, cv::Size(320, 240));
  const std::string small_path = dir_.file("small.png");
  cv::imwrite(small_path, small);
  const std::string big_path = dir_.file("big.jpg");
  cv::imwrite(big_path, cv::Mat(600, 800, CV_8UC3, cv::Scalar(90, 90, 90)));
  images.push_back(small_path);
  images.push_back(big_path);
  const RunResult r = runCalibrate(dir_, kBoardArgs, images);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, images[0] + " is 640x480")) << r.err;
  EXPECT_TRUE(contains(r.err, small_path + " is 320x240")) << r.err;
  EXPECT_TRUE(contains(r.err, big_path + " is 800x600")) << r.err;
  EXPECT_FALSE(contains(r.err, images[1])) << r.err;
}

TEST_F(CalibrateCli, TooFewUsableViewsIsRefusedWithTheCountAndTheMisses) {
  std::vector<std::string> images = goodViews(4);
  images.push_back(blank("wall.png"));
  images.push_back(blank("floor.png"));
  const RunResult r = runCalibrate(
      dir_, kBoardArgs + out("camera.yaml") + " --json '" + dir_.file("s.json") + "'", images);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "only 4 of 6 pictures show the whole board")) << r.err;
  EXPECT_TRUE(contains(r.err, "at least 8 are required")) << r.err;
  EXPECT_TRUE(contains(r.err, "10-20 pictures")) << r.err;
  EXPECT_TRUE(contains(r.err, dir_.file("wall.png"))) << r.err;
  EXPECT_TRUE(contains(r.err, dir_.file("floor.png"))) << r.err;
  EXPECT_TRUE(contains(r.err, "INNER corners")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("camera.yaml")));
  const auto j = nlohmann::json::parse(readFile(dir_.file("s.json")));
  EXPECT_EQ(j.at("ok"), false);
  EXPECT_EQ(j.at("error"), "too_few_views");
  // --min-views lowers the bar (and a warning says 10-20 are better).
  const RunResult low =
      runCalibrate(dir_, kBoardArgs + " --min-views 4" + out("camera.yaml"), images);
  EXPECT_EQ(low.code, 0) << low.err;
  EXPECT_TRUE(contains(low.err, "warning: only 4 usable views")) << low.err;
}

TEST_F(CalibrateCli, AWrongBoardSizeFindsNothingAndSaysToCountInnerCorners) {
  const RunResult r =
      runCalibrate(dir_, "--board 10x7 --square-m 0.03 --detector classic", goodViews(8));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "only 0 of 8")) << r.err;
  EXPECT_TRUE(contains(r.err, "--board 10x7 counts INNER corners")) << r.err;
}

TEST_F(CalibrateCli, ALargeReprojectionErrorIsRefused) {
  const RunResult r =
      runCalibrate(dir_, kBoardArgs + " --max-rms-px 0.01" + out("camera.yaml"), goodViews(10));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "not usable, nothing written")) << r.err;
  EXPECT_TRUE(contains(r.err, "RMS reprojection error")) << r.err;
  EXPECT_TRUE(contains(r.err, "above 0.01 px")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("camera.yaml")));
}

TEST_F(CalibrateCli, AFileThatCannotBeWrittenLeavesTheOldOneAndNoTemporary) {
  const auto views = goodViews(10);
  // A good run replaces the old file and leaves nothing beside it.
  const std::string target = dir_.write("camera.yaml", "old calibration\n");
  ASSERT_EQ(runCalibrate(dir_, kBoardArgs + out("camera.yaml"), views).code, 0);
  EXPECT_NE(readFile(target).find("camera_matrix"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(target + ".clickgo-calibrate.tmp"));
  // --out in a directory that does not exist: exit 1, said, nothing created.
  const RunResult r = runCalibrate(dir_, kBoardArgs + out("nowhere/camera.yaml"), views);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "cannot write --out")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("nowhere")));
}

TEST_F(CalibrateCli, BadUsageNamesTheOption) {
  const std::string one = goodViews(1)[0];
  using Args = std::vector<std::string>;
  const std::vector<std::pair<Args, std::string>> cases{
      {{"--board", "9", "--square-m", "0.03"}, "--board '9' is not COLSxROWS"},
      {{"--board", "9x6x2", "--square-m", "0.03"}, "--board '9x6x2' is not COLSxROWS"},
      {{"--board", "1x6", "--square-m", "0.03"}, "--board '1x6' has fewer than 2"},
      {{"--board", "9x6", "--square-m", "0"}, "--square-m must be"},
      {{"--board", "9x6", "--square-m", "-0.03"}, "--square-m must be"},
      {{"--board", "9x6", "--square-m", "nan"}, "--square-m must be"},
      {{"--square-m", "0.03"}, "--board"},
      {{"--board", "9x6"}, "--square-m"},
      {{"--board", "9x6", "--square-m", "0.03", "--detector", "fast"}, "--detector"},
      {{"--board", "9x6", "--square-m", "0.03", "--min-views", "0"}, "--min-views"},
      {{"--board", "9x6", "--square-m", "0.03", "--max-rms-px", "0"}, "--max-rms-px"},
      {{"--board", "9x6", "--square-m", "0.03", "--json", "-"}, "--json -"},
      {{"--board", "9x6", "--square-m", "0.03", "--camera-name", ""}, "--camera-name"},
      {{"--board", "9x6", "--square-m", "0.03", "--show", one + "/sub"}, "--show"},
  };
  for (auto [args, expected] : cases) {
    args.push_back(one);
    const RunResult r = runCalibrateInProcess(args);
    EXPECT_EQ(r.code, 2) << expected;
    EXPECT_TRUE(contains(r.err, expected)) << expected << ": " << r.err;
  }
  // The binary maps them to the same exit code.
  EXPECT_EQ(runCalibrate(dir_, "--board 9 --square-m 0.03", {one}).code, 2);
  const RunResult help = runCalibrate(dir_, "--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(contains(help.out, "--square-m")) << help.out;
}

TEST_F(CalibrateCli, PicturesWithoutTheBoardAreListedAndSkipped) {
  std::vector<std::string> images = goodViews(12);
  images.insert(images.begin() + 3, blank("wall.png"));
  images.push_back(blank("floor.png"));
  const std::string json = dir_.file("s.json");
  const RunResult r =
      runCalibrate(dir_, kBoardArgs + out("camera.yaml") + " --json '" + json + "'", images);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, dir_.file("wall.png") + ": board NOT found, skipped")) << r.out;
  EXPECT_TRUE(contains(r.out, dir_.file("floor.png") + ": board NOT found, skipped")) << r.out;
  EXPECT_TRUE(contains(r.out, "Result from 12 views (2 skipped)")) << r.out;
  const auto j = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(j.at("views_used"), 12);
  EXPECT_EQ(j.at("views_skipped"), 2);
  EXPECT_EQ(j.at("images").size(), 14u);
  EXPECT_EQ(j.at("images").at(3).at("found"), false);
  EXPECT_EQ(j.at("images").at(3).at("file"), dir_.file("wall.png"));
  EXPECT_EQ(j.at("images").at(0).at("found"), true);
  EXPECT_LT(j.at("images").at(0).at("rms_px").get<double>(), 0.3);
}

TEST_F(CalibrateCli, BoardsOnlyInTheMiddleAreWarnedAbout) {
  const auto images =
      writeViews(dir_, webot(), kBoard, webot().centralPoses(kBoard, 12), 0.0, "middle");
  const RunResult r = runCalibrate(dir_, kBoardArgs + out("camera.yaml"), images);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "warning: no board corners in the top-left")) << r.err;
  EXPECT_TRUE(contains(r.err, "outer thirds")) << r.err;
  EXPECT_TRUE(contains(r.err, "nearly head-on")) << r.err;
  // The varied set has none of these.
  const RunResult good = runCalibrate(dir_, kBoardArgs + out("camera2.yaml"), goodViews(15));
  ASSERT_EQ(good.code, 0) << good.err;
  EXPECT_FALSE(contains(good.err, "warning")) << good.err;
}

TEST_F(CalibrateCli, ShowWritesEveryPictureWithItsCorners) {
  std::vector<std::string> images = goodViews(10);
  images.push_back(blank("wall.png"));
  const std::string show = dir_.file("show/nested");
  const RunResult r =
      runCalibrate(dir_, kBoardArgs + out("camera.yaml") + " --show '" + show + "'", images);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& image : images) {
    const std::string drawn =
        show + "/" + std::filesystem::path(image).stem().string() + "_corners.png";
    const cv::Mat m = cv::imread(drawn, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(m.empty()) << drawn;
    EXPECT_EQ(m.size(), cv::Size(640, 480));
    EXPECT_EQ(m.channels(), 3);
  }
  // Corners are drawn in colour on a gray picture: the first view has coloured pixels.
  const cv::Mat first = cv::imread(show + "/view_01_corners.png");
  std::vector<cv::Mat> bgr;
  cv::split(first, bgr);
  EXPECT_GT(cv::norm(bgr[0], bgr[2], cv::NORM_L1), 1000.0);
}

TEST_F(CalibrateCli, YamlGoesToStandardOutputWithoutOut) {
  const RunResult r =
      runCalibrate(dir_, kBoardArgs + " --camera-name 'head cam: left'", goodViews(10));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "Result from 10 views")) << r.err;  // the report
  EXPECT_TRUE(contains(r.out, "distortion_model: plumb_bob")) << r.out;
  const std::string file = dir_.file("from_stdout.yaml");
  std::ofstream(file) << r.out;
  const core::CameraIntrinsics k = core::loadCameraInfo(file);
  EXPECT_EQ(k.camera_name, "head cam: left");
  EXPECT_EQ(k.width_px, 640);
  EXPECT_NEAR(k.fx, 532.5, 0.005 * 532.5);
}

TEST_F(CalibrateCli, JsonCanGoToStandardOutput) {
  const std::string yaml = dir_.file("camera.yaml");
  const RunResult r =
      runCalibrate(dir_, kBoardArgs + out("camera.yaml") + " --json -", goodViews(10));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ok"), true);
  EXPECT_EQ(j.at("out"), yaml);
  EXPECT_EQ(j.at("image_width"), 640);
  EXPECT_EQ(j.at("coverage_cells").size(), 9u);
  EXPECT_TRUE(contains(r.err, "Wrote " + yaml)) << r.err;
  EXPECT_NEAR(j.at("fx").get<double>(), core::loadCameraInfo(yaml).fx, 1e-6);
}

TEST_F(CalibrateCli, TheFileHasTheCameraInfoKeys) {
  const RunResult r = runCalibrate(dir_, kBoardArgs + out("camera.yaml"), goodViews(10));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = readFile(dir_.file("camera.yaml"));
  for (const char* key :
       {"\nimage_width: 640\n", "\nimage_height: 480\n", "\ncamera_name: camera\n",
        "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [", "\ndistortion_model: plumb_bob\n",
        "\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [",
        "\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, "
        "0.0, 0.0, 1.0]\n",
        "\nprojection_matrix:\n  rows: 3\n  cols: 4\n  data: ["}) {
    EXPECT_TRUE(contains(text, key)) << key << "\n" << text;
  }
  EXPECT_EQ(text.rfind("# camera_info written by clickgo-calibrate from 10 views", 0), 0u) << text;
}

}  // namespace
}  // namespace clickgo::test
