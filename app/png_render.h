// The entry point of libmocaptopo_png.so, which figures.cc loads with dlopen (see png_render.cc).
#pragma once

#include <cstddef>

extern "C" {
// Receives the PNG's bytes in pieces; returns 0, or non-zero to stop the writing.
using PngSink = int (*)(void* closure, const unsigned char* data, unsigned int length);
// Renders `svg` and hands the PNG to `sink`. Returns 0, or non-zero with the reason in `error`.
int mocaptopo_svg_to_png(const char* svg, size_t size, PngSink sink, void* closure, char* error, size_t error_size);
}
