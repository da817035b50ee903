#pragma once
// A PNG of the xy projection, discs to scale (Cairo): large spheres yellow, small purple,
// as in the paper's snapshots. Periodic images are drawn where a disc crosses the box edge.
#include <algorithm>
#include <stdexcept>
#include <string>

#include <cairo.h>

#include <granular/core/particles.hpp>

namespace granular {

template <bool Rot>
void write_png_snapshot(const std::string& path, const particle_store<Rot>& p, real Lx, real Ly,
                        int pixels = 1000, const std::string& caption = "") {
  const int w = pixels, h = static_cast<int>(pixels * Ly / Lx);
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const real sx = w / Lx, sy = h / Ly;
  // Small spheres first, so the large ones (drawn over them) stay visible, as in the paper.
  for (int pass = 1; pass >= 0; --pass)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool large = p.species[i] == 0;
      if (large != (pass == 0)) continue;
      if (large) cairo_set_source_rgb(cr, 0.98, 0.85, 0.10);
      else cairo_set_source_rgb(cr, 0.45, 0.20, 0.60);
      const real r = p.radius[i];
      for (int ix = -1; ix <= 1; ++ix)
        for (int iy = -1; iy <= 1; ++iy) {
          const real x = p.position[i].x() + ix * Lx, y = p.position[i].y() + iy * Ly;
          if (x + r < 0 || x - r > Lx || y + r < 0 || y - r > Ly) continue;
          cairo_arc(cr, x * sx, h - y * sy, r * sx, 0, 2 * pi);
          cairo_fill_preserve(cr);
          cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
          cairo_set_line_width(cr, std::max(0.5, 0.04 * r * sx));
          cairo_stroke(cr);
          if (large) cairo_set_source_rgb(cr, 0.98, 0.85, 0.10);
          else cairo_set_source_rgb(cr, 0.45, 0.20, 0.60);
        }
    }
  if (!caption.empty()) {
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_rectangle(cr, 0, 0, w, 24);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 16);
    cairo_move_to(cr, 6, 18);
    cairo_show_text(cr, caption.c_str());
  }
  const cairo_status_t st = cairo_surface_write_to_png(surf, path.c_str());
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cannot write PNG '" + path + "'");
}

} // namespace granular
