// clickgo-project: pixel -> floor and floor -> pixel for a robot file (docs/CONTRACT.md
// §Project command line).
#include <cstdio>

#include "project_cli.hpp"

int main(int argc, char** argv) {
  return clickgo::tools::runProjectCli(argc, argv, stdin, stdout, stderr);
}
