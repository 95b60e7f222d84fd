#include "clickgo/console/status_text.hpp"

#include <QObject>
#include <cmath>

namespace clickgo::console {

QString formatMilliseconds(double seconds) {
  if (!std::isfinite(seconds)) {
    return QStringLiteral("\u2014");
  }
  const double ms = seconds * 1000.0;
  if (ms < 0.1) {
    return QStringLiteral("< 0.1 ms");
  }
  // Round first, so 9.96 ms reads "10 ms" and not "10.0 ms".
  const double tenths = std::round(ms * 10.0) / 10.0;
  if (tenths < 10.0) {
    return QStringLiteral("%1 ms").arg(tenths, 0, 'f', 1);
  }
  return QStringLiteral("%1 ms").arg(std::round(ms), 0, 'f', 0);
}

QString headingWords(double turn_deg) {
  const long deg = std::lround(turn_deg);
  if (deg == 0) {
    return QObject::tr("facing as now");
  }
  if (deg >= 180 || deg <= -180) {
    return QObject::tr("turned around (180°)");
  }
  return deg > 0 ? QObject::tr("turned %1° left").arg(deg)
                 : QObject::tr("turned %1° right").arg(-deg);
}

QString breakableText(const QString& text) {
  constexpr int kLongWord = 20;
  constexpr int kPiece = 14;
  const QChar zwsp(0x200B);
  QString out;
  out.reserve(text.size() + text.size() / kPiece + 1);
  int start = 0;
  while (start < text.size()) {
    int end = start;
    while (end < text.size() && !text.at(end).isSpace()) {
      ++end;
    }
    const QString word = text.mid(start, end - start);
    if (word.size() <= kLongWord) {
      out += word;
    } else {
      int since_break = 0;
      for (int i = 0; i < word.size(); ++i) {
        const QChar c = word.at(i);
        out += c;
        ++since_break;
        const bool chance = c == '/' || c == '_' || c == '.' || c == ':' || c == '=';
        // Never between the two halves of a surrogate pair (an emoji, a rare CJK character).
        if (i + 1 < word.size() && !c.isHighSurrogate() && (chance || since_break >= kPiece)) {
          out += zwsp;
          since_break = 0;
        }
      }
    }
    while (end < text.size() && text.at(end).isSpace()) {
      out += text.at(end++);
    }
    start = end;
  }
  return out;
}

}  // namespace clickgo::console
