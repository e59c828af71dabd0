// facecap board render: a printable calibration target at true scale.
#include <filesystem>

#include "../cli.h"
#include "facecap/calib/board.h"
#include "facecap/calib/board_render.h"

namespace facecap::app {

void add_board_commands(CLI::App& root, Context& ctx) {
  CLI::App* group = root.add_subcommand("board", "calibration boards");
  group->require_subcommand(1);
  CLI::App* render = group->add_subcommand(
      "render",
      "write a printable calibration target at true scale (PNG at --dpi, or vector SVG/PDF) with its spec and a "
      "50 mm scale bar in the margin");
  struct Args {
    std::string board, out;
    double dpi = 300;
  };
  auto args = std::make_shared<Args>();
  render->add_option("--board", args->board, "the board file (BOARD.yaml, docs/formats.md)")->required();
  render->add_option("--out", args->out, "the print: FILE.png, FILE.svg or FILE.pdf (by extension)")->required();
  render->add_option("--dpi", args->dpi, "resolution of a PNG print, dots per inch (50..2400; default 300)")
      ->check(CLI::Range(50.0, 2400.0));
  render->callback([&ctx, args] {
    ctx.action = [&ctx, args] {
      const calib::BoardSpec spec = calib::read_board_file(args->board);
      calib::write_board_print(spec, args->out, args->dpi);
      const nlohmann::json result = {{"board", args->board},
                                     {"out", args->out},
                                     {"description", calib::describe_board(spec)},
                                     {"width_m", spec.width_m()},
                                     {"height_m", spec.height_m()},
                                     {"corners", calib::board_corners(spec).size()},
                                     {"markers", calib::board_tags(spec).size()}};
      ctx.report(result, [&](std::ostream& out) {
        out << "wrote " << args->out << ": " << calib::describe_board(spec) << "\n";
      });
      return 0;
    };
  });
}

}  // namespace facecap::app
