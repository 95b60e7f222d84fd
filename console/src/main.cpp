// clickgo-console: the operator console. All logic is in clickgo_console_lib.
#include "clickgo/console/console_app.hpp"

int main(int argc, char** argv) {
  return clickgo::console::runConsole(argc, argv);
}
