#pragma once
#include <cstdint>
#include <string>

#include "termes/render/Scene.hpp"

namespace termes::render {

/// How render_svg() draws a scene.
struct RenderOptions {
  /// Side of a grid cell (and of a block cube) in pixels; 0 = choose one so
  /// that each view fits in about `view_width` x `view_height`.
  double cell = 0;
  double view_width = 640;
  double view_height = 720;
  /// Leave out the blocks that their three neighbours in front hide
  /// entirely (the picture is the same, the file much smaller).
  bool cull_hidden = true;
  bool tree = true;    ///< draw the spanning tree when the scene has one
  bool legend = true;  ///< the legend under the views
  std::string title;   ///< empty: a line saying what, when, and operations so far
};

/// Largest scene render_svg() draws: grid cells, and block cubes after culling.
inline constexpr int64_t kMaxRenderCells = int64_t{1} << 20;
inline constexpr int64_t kMaxRenderBlocks = int64_t{1} << 20;

/// One SVG picture of a scene: an isometric view of the block cubes (three
/// shaded faces each, drawn back to front; temporary blocks in the ramp
/// colour), and beside it a top-down view of the heights with the spanning
/// tree over it (an edge per cell with a parent cell, a short stub to the
/// boundary per cell whose parent is S) and the robots coloured by id;
/// under them a legend, over them a title line.
///
/// Elements carry classes and data attributes so that a program can read
/// the picture back: `g.block.goal|ramp[data-r][data-c][data-z]`,
/// `rect.cell[data-r][data-c][data-h][data-target]`, `line.tree-edge[data-from][data-to]`,
/// `line.tree-stub[data-cell]`, `g.robot[data-robot][data-place][data-r][data-c][data-carrying]`.
/// Throws InputError naming the scene when it is larger than the limits above.
std::string render_svg(const Scene& scene, const RenderOptions& options = {});

/// Renders an SVG document to a PNG file with librsvg and cairo, at the
/// document's own size in pixels (scaled down to fit 16384 x 16384), on
/// white. Throws InputError naming `path` if it cannot be written, and
/// std::runtime_error if librsvg refuses the SVG.
void write_png(const std::string& svg, const std::string& path);

/// Writes `svg` to `path` as a PNG when the path ends in .png, as the SVG
/// text when it ends in .svg, or to standard output for "-". Throws
/// InputError naming `path` for any other ending or a failed write.
void write_picture(const std::string& svg, const std::string& path);
/// The InputError write_picture() would throw for the ending of `path`, or
/// nothing: lets a long run refuse a bad output name before it starts.
void check_picture_path(const std::string& path);

}  // namespace termes::render
