// `pbgi compare A B [options]`: reads two images, prints core/image_compare.h's figures as a
// report or JSON, writes the false-colour error image, and returns idiff's exit status
// (cli/compare_options.h). docs/compare.md is its manual.
#pragma once

namespace pbgi::cli {

// argv[0] is "compare". Prints errors itself (one line on stderr) and never throws.
int run_compare(int argc, const char* const* argv);

}  // namespace pbgi::cli
