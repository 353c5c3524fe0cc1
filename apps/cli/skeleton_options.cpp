#include "skeleton_options.hpp"

namespace reebshape::cli {

void add_skeleton_options(CLI::App& app, SkeletonOptions& o) {
  app.add_option("--g", o.measure,
                 "the measure whose minima are the constrictions: curvature, perimeter, area")
      ->capture_default_str();
  SkeletonParams& p = o.params;
  app.add_option("--samples", p.sampling.samples_per_arc,
                 "contours per arc (0: about the square root of the arc's vertex count, 4..128)");
  app.add_flag("--every-vertex", o.every_vertex, "one contour between every two consecutive vertex values");
  app.add_option("--curvature-radius", p.measures.curvature_radius,
                 "curvature-index sphere radius, as a fraction of the contour's radius P/2pi")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--curvature-points", p.measures.curvature_points,
                 "curvature-index evaluations per contour (0: at every contour point)")
      ->capture_default_str();
  app.add_option("--curvature-spacing", p.measures.curvature_spacing,
                 "evaluate the curvature on contours this many contour radii apart (interpolated between)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fine-curvature-radius", p.fine_curvature_radius,
                 "also look for constrictions in the curvature index at this sphere radius, a fraction "
                 "of the contour's radius (kept where none of the main scale is close; 0: one scale only)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 4.0));
  app.add_option("--smoothing", p.constrictions.smoothing, "Gaussian smoothing of g(f), sigma in samples")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--prominence", p.constrictions.min_prominence,
                 "smallest prominence of a constriction's minimum")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--min-rise", p.constrictions.min_rise,
                 "smallest rise of g on the lower side of a constriction's minimum (relative to the "
                 "minimum for perimeter and area)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--end-margin", p.constrictions.end_margin,
                 "ignore minima in this fraction of the arc's f-range at each end")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  app.add_option("--suppression", p.constrictions.suppression,
                 "keep the deepest of minima closer than this many contour radii")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--girth-rise", p.constrictions.girth_rise,
                 "the girth's rise (or fall, to 1/(1 + this)) that counts on each side of a constriction "
                 "within --neck-window: falling on both sides (a bulge) rejects it, on one (a taper) asks "
                 "--taper-prominence")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--neck-window", p.constrictions.neck_window,
                 "the neighbourhood of a constriction, in contour radii (P/2pi) along the skeleton")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--perimeter-tolerance", p.constrictions.perimeter_tolerance,
                 "kept for compatibility (written in the JSON parameters), no effect")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--taper-prominence", p.constrictions.taper_prominence,
                 "the prominence a constriction on a taper (the girth thinning on one side only) needs")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option(
         "--junctions", p.junctions.enabled,
         "the skeleton's limb junctions: joints where a limb meets the body without narrowing (false: none)")
      ->capture_default_str();
  app.add_flag("--junction-splits", p.junctions.splits,
               "junctions also on the branches above split saddles (limbs hanging above a split, "
               "e.g. for a height field)");
  app.add_option("--junction-share", p.junctions.max_share,
                 "a limb carries at most this share of its saddle's branches' girth")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--junction-core-share", p.junctions.core_share,
                 "at a core saddle (where the body's halves meet), a branch that ends at no tip carries "
                 "at most this share of the girth")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--junction-offset", p.junctions.offset,
                 "a junction's distance from its saddle, in contour radii (P/2pi) along the arc")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--junction-widening", p.junctions.max_widening,
                 "contours wider than this many times the limb's radius are the saddle's flare: the "
                 "junction is the first past it")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& input) {
            double v = 0;
            if (!CLI::detail::lexical_cast(input, v) || !(v >= 1)) return "Value " + input + " below 1";
            return std::string{};
          },
          "FLOAT >= 1"));
  app.add_option("--junction-min-length", p.junctions.min_length,
                 "a limb is at least this many of its radii long from its junction to its arc's end "
                 "(0: not tested)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

SkeletonParams SkeletonOptions::resolved() const {
  SkeletonParams p = params;
  p.constriction_measure = measure_kind_from_name(measure);
  p.sampling.every_vertex = every_vertex;
  return p;
}

}  // namespace reebshape::cli
