// SVG to PNG with librsvg and Cairo, in a module of its own (libmocaptopo_png.so) that figures.cc
// loads only when it writes a PNG: librsvg brings some 45 shared libraries (GLib, Pango, HarfBuzz,
// fontconfig, X11...), and loading them made every run of mocaptopo start about twice as slow.
#include <cairo.h>
#include <librsvg/rsvg.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "png_render.h"

namespace {

void SetError(char* error, size_t size, const std::string& reason) {
  if (size == 0) return;
  std::strncpy(error, reason.c_str(), size - 1);
  error[size - 1] = '\0';
}

std::string Take(GError* error) {
  const std::string reason = error ? error->message : "unknown";
  if (error) g_error_free(error);
  return reason;
}

}  // namespace

extern "C" int mocaptopo_svg_to_png(const char* svg, size_t size, PngSink sink, void* closure, char* error,
                                    size_t error_size) {
  GError* failure = nullptr;
  RsvgHandle* handle = rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg), size, &failure);
  if (!handle) {
    SetError(error, error_size, "the SVG did not parse: " + Take(failure));
    return 1;
  }
  gdouble width = 0, height = 0;
  rsvg_handle_get_intrinsic_size_in_pixels(handle, &width, &height);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(width)),
                                                        static_cast<int>(std::ceil(height)));
  cairo_t* cr = cairo_create(surface);
  const RsvgRectangle viewport{0, 0, width, height};
  const bool drawn = rsvg_handle_render_document(handle, cr, &viewport, &failure);
  cairo_destroy(cr);
  g_object_unref(handle);
  int status = 0;
  if (!drawn) {
    SetError(error, error_size, "rendering failed: " + Take(failure));
    status = 1;
  } else {
    struct Closure {
      PngSink sink;
      void* closure;
    } target{sink, closure};
    const auto write = [](void* c, const unsigned char* data, unsigned int length) {
      const auto* t = static_cast<Closure*>(c);
      return t->sink(t->closure, data, length) == 0 ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
    };
    if (cairo_surface_write_to_png_stream(surface, write, &target) != CAIRO_STATUS_SUCCESS) {
      SetError(error, error_size, "PNG encoding failed");
      status = 1;
    }
  }
  cairo_surface_destroy(surface);
  return status;
}
