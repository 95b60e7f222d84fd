# Qt5 operator console.
