#pragma once
// The spatial-consistency pass that follows the per-pixel decoder (decode_into calls it).
//
// With phase shifting, a pixel's position is the phase's place within a period plus the period the
// Gray code picks. A pixel whose period is picked wrong, or whose phase is washed out (a surface seen
// so obliquely that one camera pixel spans most of a fringe, or a pixel that mixes light from both
// sides of an occlusion), lands a large fraction of a period away from where its neighbours say it
// should be, and neither the phase-Gray check nor the triangulation's column/row check sees it: the
// wrong column still lies on the epipolar line. On a surface, neighbouring camera pixels see
// neighbouring projector pixels: a few projector pixels apart even at grazing angles. So two
// 8-connected neighbours whose decoded columns (or rows) differ by more than
// max_neighbour_jump_periods of the phase period (sqrt(2) times that for diagonal neighbours) are
// both rejected: one of them is wrong, or both straddle an occlusion, where a camera pixel mixes two
// surfaces and belongs to neither. (8 neighbours rather than 4: the wrong bands run along
// silhouettes at any angle; on the virtual face 0.70 mm RMS against 0.78, for 0.1 % of coverage.)
//
// Only directions decoded with phase are checked: Gray code alone has no period, and its pixels
// are already exact to +-0.5 px or wrong in a way the Moreno-Taubin bit rule has judged.

#include "facecap/structured_light/decode.h"

namespace facecap::structured_light {

// Rejects (NaN in column and row, 0 in mask and confidence) every decoded pixel with an 8-connected
// decoded neighbour more than max_column_jump_px projector px away in `column`, or
// max_row_jump_px in `row` (sqrt(2) times that diagonally); a limit <= 0 checks nothing in that
// direction. Decisions are taken on the maps as they come in, so rejections do not spread. Returns
// the number of pixels rejected.
long reject_neighbour_jumps(Decoded& decoded, double max_column_jump_px, double max_row_jump_px);

}  // namespace facecap::structured_light
