// PNG output through librsvg (SVG to cairo) and cairo (cairo to PNG).
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <cairo.h>
#include <fmt/format.h>
#include <librsvg/rsvg.h>

#include "termes/core/InputError.hpp"
#include "termes/render/Svg.hpp"

namespace termes::render {

namespace {

constexpr double kMaxPngSide = 16384;

struct GObjectUnref {
  void operator()(RsvgHandle* h) const { g_object_unref(h); }
};
struct SurfaceDestroy {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct CairoDestroy {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

std::string take_message(GError* error) {
  std::string message = error ? error->message : "unknown error";
  if (error) g_error_free(error);
  return message;
}

}  // namespace

void write_png(const std::string& svg, const std::string& path) {
  GError* error = nullptr;
  std::unique_ptr<RsvgHandle, GObjectUnref> handle(rsvg_handle_new_from_data(
      reinterpret_cast<const guint8*>(svg.data()), static_cast<gsize>(svg.size()), &error));
  if (!handle) throw std::runtime_error("librsvg refused the SVG: " + take_message(error));
  gdouble width = 0, height = 0;
  if (!rsvg_handle_get_intrinsic_size_in_pixels(handle.get(), &width, &height) || width <= 0 ||
      height <= 0)
    throw std::runtime_error("the SVG has no size in pixels");
  const double scale = std::min(1.0, kMaxPngSide / std::max(width, height));
  const int w = static_cast<int>(std::ceil(width * scale));
  const int h = static_cast<int>(std::ceil(height * scale));
  std::unique_ptr<cairo_surface_t, SurfaceDestroy> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(
        fmt::format("cairo cannot make a {}x{} image: {}", w, h,
                    cairo_status_to_string(cairo_surface_status(surface.get()))));
  std::unique_ptr<cairo_t, CairoDestroy> cr(cairo_create(surface.get()));
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  const RsvgRectangle viewport{0, 0, width * scale, height * scale};
  if (!rsvg_handle_render_document(handle.get(), cr.get(), &viewport, &error))
    throw std::runtime_error("librsvg cannot render the SVG: " + take_message(error));
  cairo_surface_flush(surface.get());
  const cairo_status_t status = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path, fmt::format("cannot write PNG: {}", cairo_status_to_string(status)));
}

}  // namespace termes::render
