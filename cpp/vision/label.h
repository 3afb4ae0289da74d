#pragma once
// What a block face looks like, shared by the renderer (which prints it) and the detector
// (which measures it): a square paper label centred on the face, printed in near-black ink with
// a square ring and, inside the ring, the block's glyph. All lengths are fractions of the face's
// edge. The detector measures the ring's outer edge, so the margin of paper outside the ring
// (kPaper - kRingOuter) / 2 is what keeps two touching blocks' rings apart.
//
//   face edge              1.00   (the block's own colour shows outside the label)
//   paper label            0.90
//   ring, outer edge       0.70   (the square the detector measures)
//   ring, inner edge       0.46
//   glyph box              0.32   (the glyph is scaled to fit this square)

namespace cogbaxter::vision::label {

constexpr double kPaper = 0.90;
constexpr double kRingOuter = 0.70;
constexpr double kRingInner = 0.46;
constexpr double kGlyphBox = 0.32;

/// The square the detector samples the glyph in: a little larger than the glyph box, so that a
/// slightly misplaced grid still sees the whole glyph, yet inside the ring's inner edge.
constexpr double kDecodeSpan = 0.40;

/// Albedos of the label's paper and ink (fractions of full scale; the paper is a warm white).
constexpr double kPaperRgb[3] = {0.93, 0.92, 0.88};
constexpr double kInkRgb[3] = {0.07, 0.07, 0.08};

}  // namespace cogbaxter::vision::label
