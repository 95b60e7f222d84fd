// Status panel formatting: durations that stay readable from microseconds to seconds, headings
// in words, long tokens that can wrap.
#include <gtest/gtest.h>

#include <QRegularExpression>
#include <limits>

#include "clickgo/console/status_text.hpp"

using clickgo::console::breakableText;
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

TEST(StatusText, LongTokensGetBreakChancesOrdinaryWordsDoNot) {
  const QChar zwsp(0x200B);
  const QString plain = "Driving around an obstacle, replanning";
  EXPECT_EQ(breakableText(plain), plain);  // no word longer than 20 characters
  const QString path = "/var/log/clickgo/navigation_replanning.jsonl";
  const QString broken = breakableText("see " + path + " now");
  EXPECT_TRUE(broken.startsWith("see /"));
  EXPECT_TRUE(broken.endsWith(" now"));
  EXPECT_EQ(QString(broken).remove(zwsp), "see " + path + " now");  // the same words
  for (const QString& piece : broken.split(QRegularExpression(QString("[ ") + zwsp + "]"))) {
    EXPECT_LE(piece.size(), 14) << piece.toStdString();
  }
  // A long run without any punctuation is cut every 14 characters.
  const QString run(40, QChar('x'));
  EXPECT_EQ(breakableText(run).count(zwsp), 2);
  // Characters outside the BMP (two UTF-16 units each) are never split in half.
  const QString emoji = QString::fromUtf8("\xF0\x9F\xA4\x96");  // U+1F916, a robot face
  const QString wide = "a" + emoji.repeated(20);  // odd offset: a plain cut would split one
  const QString cut = breakableText(wide);
  for (int i = 0; i < cut.size(); ++i) {
    if (cut.at(i) == zwsp) {
      ASSERT_GT(i, 0);
      EXPECT_FALSE(cut.at(i - 1).isHighSurrogate()) << "a break inside a surrogate pair at " << i;
    }
  }
  EXPECT_EQ(QString(cut).remove(zwsp), wide);
}
