#pragma once
// Pictures of a board: the exact grey image a simulator or a test renders, and the printable
// target `facecap board render` writes (PNG at a dpi, SVG, PDF) with its spec in the margin.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "facecap/calib/board.h"

namespace facecap::calib {

// The board at true scale, 8-bit grey (0 black, 255 white), with a white margin of `margin_px`
// on every side. Each pixel holds the exact area coverage of the black print (anti-aliased box
// filter), so edges that fall between pixels are grey in proportion.
// Mapping: the board point (X, Y) (metres, board frame) is at pixel coordinate
//   u = margin_px - 0.5 + X * pixels_per_metre,  v = margin_px - 0.5 + Y * pixels_per_metre
// (the centre of the top-left pixel is (0, 0)), i.e. the pattern's top-left corner is the top-left
// edge of pixel (margin_px, margin_px). Size: 2 margin_px + ceil(width_m * pixels_per_metre) across.
// Throws facecap::Error (usage) when the image would be empty or beyond 2^28 pixels.
cv::Mat render_board(const BoardSpec& spec, double pixels_per_metre, int margin_px);

// One line that says what the board is: type, size, squares, markers, dictionary.
std::string describe_board(const BoardSpec& spec);

// Writes a printable target by the extension of `path`: .png (at `dpi`, with a 1-pixel-exact
// raster), .svg or .pdf (vector, page sized to the board plus a 15 mm margin, millimetres true).
// The spec and a 50 mm scale bar are printed in the margin so a print can be checked with a ruler.
// Written atomically. Throws facecap::Error: usage (unknown extension, dpi out of 50..2400), io.
void write_board_print(const BoardSpec& spec, const std::filesystem::path& path, double dpi);

}  // namespace facecap::calib
