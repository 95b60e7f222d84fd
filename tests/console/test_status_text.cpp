// Status panel formatting: durations that stay readable from microseconds to seconds, and
// headings in words.
#include <gtest/gtest.h>

#include <limits>

#include "clickgo/console/status_text.hpp"

using clickgo::console::formatMilliseconds;
using clickgo::console::headingWords;

TEST(StatusText, SubMillisecondRoundTripIsNotZero) {
  // Loopback round trips are a few hundred microseconds: never "0 ms".
  EXPECT_EQ(formatMilliseconds(0.00035), "0.4 ms");
  EXPECT_EQ(formatMilliseconds(0.00012), "0.1 ms");
  EXPECT_EQ(formatMilliseconds(0.00004), "< 0.1 ms");
  EXPECT_EQ(formatMilliseconds(0.0), "< 0.1 ms");
}

TEST(StatusText, OneDecimalBelowTenThenWholeMilliseconds) {
  EXPECT_EQ(formatMilliseconds(0.0042), "4.2 ms");
  EXPECT_EQ(formatMilliseconds(0.00949), "9.5 ms");
  EXPECT_EQ(formatMilliseconds(0.00996), "10 ms");  // rounds up into the next range
  EXPECT_EQ(formatMilliseconds(0.0184), "18 ms");
  EXPECT_EQ(formatMilliseconds(1.25), "1250 ms");
}

TEST(StatusText, NegativeAndNonFiniteValues) {
  // A slightly negative video delay comes from clock-offset noise, not from the future.
  EXPECT_EQ(formatMilliseconds(-0.002), "< 0.1 ms");
  EXPECT_EQ(formatMilliseconds(std::numeric_limits<double>::quiet_NaN()), "\u2014");
  EXPECT_EQ(formatMilliseconds(std::numeric_limits<double>::infinity()), "\u2014");
}

TEST(StatusText, HeadingInWords) {
  EXPECT_EQ(headingWords(45.0), QString::fromUtf8("turned 45° left"));
  EXPECT_EQ(headingWords(-90.0), QString::fromUtf8("turned 90° right"));
  EXPECT_EQ(headingWords(14.6), QString::fromUtf8("turned 15° left"));  // whole degrees
  EXPECT_EQ(headingWords(180.0), QString::fromUtf8("turned around (180°)"));
  EXPECT_EQ(headingWords(-179.8), QString::fromUtf8("turned around (180°)"));
  EXPECT_EQ(headingWords(0.3), "facing as now");
}
