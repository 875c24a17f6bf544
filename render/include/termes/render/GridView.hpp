#pragma once
#include <string_view>

namespace termes::render {

/// The script that draws a workspace top-down in a page (cells shaded by
/// height, ramp blocks in their own colour, robots coloured by id): the
/// JavaScript of render/src/grid_view.js, which defines termesGridView().
/// The offline replay page and the live dashboard both inline it, so the
/// two draw the same picture from one piece of code. It contains no
/// "</script" and loads nothing.
std::string_view grid_view_script();

}  // namespace termes::render
