/// @file test_annexb.cpp
/// @brief The Annex B helpers on hand-made byte strings: start codes of 3 and 4 bytes,
/// trailing zeros, units without a start code, and what checkAccessUnit refuses.

#include <gtest/gtest.h>

#include "clickgo/video/annexb.hpp"

namespace clickgo::video::annexb {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::string check(const Bytes& b) {
  return checkAccessUnit(b.data(), b.size());
}

// NAL headers: ref_idc 3 for SPS / PPS / IDR, as encoders write them.
constexpr std::uint8_t kSps = 0x67, kPps = 0x68, kIdr = 0x65, kP = 0x41, kSei = 0x06, kAud = 0x09;

TEST(AnnexB, SplitsThreeAndFourByteStartCodes) {
  const Bytes b = {0,    0, 0, 1, kSps, 0x42, 0xc0, 0x1e, 0,    0,    1,   kPps,
                   0xce, 0, 0, 0, 1,    kIdr, 0x88, 0x84, 0x00, 0x03, 0x01};
  const auto units = splitNalUnits(b.data(), b.size());
  ASSERT_EQ(units.size(), 3u);
  EXPECT_EQ(units[0].type, kNalSps);
  EXPECT_EQ(units[0].ref_idc, 3);
  EXPECT_EQ(units[0].offset, 4u);
  EXPECT_EQ(units[0].size, 4u);
  EXPECT_EQ(units[0].start_code_size, 4u);
  EXPECT_EQ(units[1].type, kNalPps);
  EXPECT_EQ(units[1].offset, 11u);
  EXPECT_EQ(units[1].size, 2u);
  EXPECT_EQ(units[1].start_code_size, 3u);
  EXPECT_EQ(units[2].type, kNalIdr);
  EXPECT_EQ(units[2].offset, 17u);
  EXPECT_EQ(units[2].size, 6u);  // 00 03 01 is emulation prevention, not a start code
  EXPECT_EQ(units[2].start_code_size, 4u);
  EXPECT_FALSE(units[2].forbidden_bit);
  EXPECT_EQ(describe(b.data(), b.size()), "SPS PPS IDR");
  EXPECT_TRUE(isIdr(b.data(), b.size()));
  EXPECT_TRUE(hasSpsPps(b.data(), b.size()));
  EXPECT_EQ(check(b), "");
}

TEST(AnnexB, TrailingZerosAndEmptyUnitsAreNotUnits) {
  const Bytes b = {0, 0, 1, kP, 0x9a, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, kSei, 0x05, 0, 0};
  const auto units = splitNalUnits(b.data(), b.size());
  ASSERT_EQ(units.size(), 2u);
  EXPECT_EQ(units[0].type, kNalSlice);
  EXPECT_EQ(units[0].size, 2u);
  EXPECT_EQ(units[1].type, kNalSei);
  EXPECT_EQ(units[1].size, 2u);
}

TEST(AnnexB, BytesWithoutStartCode) {
  const Bytes none = {0x65, 0x88, 0x84, 0x21};
  EXPECT_TRUE(splitNalUnits(none.data(), none.size()).empty());
  EXPECT_FALSE(startsWithStartCode(none.data(), none.size()));
  EXPECT_NE(check(none), "");
  EXPECT_TRUE(splitNalUnits(nullptr, 100).empty());
  EXPECT_FALSE(startsWithStartCode(nullptr, 4));
  const Bytes tiny = {0, 0};
  EXPECT_TRUE(splitNalUnits(tiny.data(), tiny.size()).empty());
  // Leading garbage is not a unit, and the access unit check says so.
  const Bytes lead = {0x12, 0x34, 0, 0, 1, kP, 0x9a};
  EXPECT_EQ(splitNalUnits(lead.data(), lead.size()).size(), 1u);
  EXPECT_FALSE(startsWithStartCode(lead.data(), lead.size()));
  EXPECT_NE(check(lead), "");
}

TEST(AnnexB, CheckAccessUnitSaysWhatIsWrong) {
  EXPECT_EQ(check({0, 0, 1, kP, 0x9a}), "");
  EXPECT_EQ(check({0, 0, 1, kAud, 0xf0, 0, 0, 1, kP, 0x9a}), "");
  EXPECT_NE(check({0, 0, 1, kIdr, 0x88}).find("without SPS and PPS"), std::string::npos);
  EXPECT_NE(check({0, 0, 1, kSps, 0x42, 0, 0, 1, kIdr, 0x88}).find("without SPS and PPS"),
            std::string::npos);
  EXPECT_NE(check({0, 0, 1, kP, 0x9a, 0, 0, 1, kSps, 0x42}).find("after a slice"),
            std::string::npos);
  EXPECT_NE(
      check({0, 0, 1, kSps, 0x42, 0, 0, 1, kPps, 0xce, 0, 0, 1, kIdr, 0x88, 0, 0, 1, kP, 0x9a})
          .find("IDR and non-IDR"),
      std::string::npos);
  EXPECT_NE(check({0, 0, 1, 0xe5, 0x88}).find("forbidden_zero_bit"), std::string::npos);
  EXPECT_EQ(check({0, 0, 1, kSps, 0x42, 0, 0, 1, kPps, 0xce}), "no slice");
  EXPECT_NE(check({0, 0, 1, 0x02, 0x01}).find("data-partitioned"), std::string::npos);
  EXPECT_NE(check({0, 0, 1, 0x0e, 0x01, 0, 0, 1, kP, 0x9a}).find("not expected"),
            std::string::npos);
}

TEST(AnnexB, NamesOfTypes) {
  EXPECT_EQ(nalTypeName(kNalIdr), "IDR");
  EXPECT_EQ(nalTypeName(kNalSps), "SPS");
  EXPECT_EQ(nalTypeName(kNalPps), "PPS");
  EXPECT_EQ(nalTypeName(kNalSlice), "slice");
  EXPECT_EQ(nalTypeName(20), "type 20");
  EXPECT_TRUE(isVcl(1));
  EXPECT_TRUE(isVcl(5));
  EXPECT_FALSE(isVcl(6));
  EXPECT_FALSE(isVcl(0));
}

}  // namespace
}  // namespace clickgo::video::annexb
