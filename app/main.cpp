// facecap: argument parsing and wiring only; the work lives in the layer libraries.
#include "cli.h"

int main(int argc, char** argv) { return facecap::app::run(argc, argv); }
