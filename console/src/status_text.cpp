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

}  // namespace clickgo::console
