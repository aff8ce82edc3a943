// crustfill command-line tool (contract: README.md, "Command line").
#include <cstdio>
#include <cstring>
#include <string>

#include "crustfill/crustfill.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: crustfill reconstruct|fill|delaunay|inspect|convert ...\n");
    return 2;
  }
  std::fprintf(stderr, "crustfill: '%s' is not built yet\n", argv[1]);
  return 2;
}
