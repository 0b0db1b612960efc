#pragma once
// Lossless coding of a dome's entries for .gbrdf format version 3 (docs/table-format.md): the
// tags and the 16-bit value and standard-error codes of LogQuantizer, exactly as versions 1 and 2
// store them, in fewer bits. A table decoded from version 3 is therefore bit for bit the table of
// versions 1 and 2: the same codes, so the same error.
//
// Why it pays: neighbouring leaves of one incidence hold nearly the same BRDF, and the
// wavelengths of one entry share their rays. Each code is predicted from codes already coded and
// only the residual is stored, with an adaptive Rice code (Golomb 1966, "Run-length encodings";
// Rice 1979; the parameter adapted from the running mean of the residuals' magnitude as in
// LOCO-I, Weinberger, Seroussi & Sapiro 2000, "The LOCO-I lossless image compression algorithm",
// Sec. 3.2). A residual of magnitude m costs about log2(m) + 2 bits, and m is set by the Monte
// Carlo noise: a 6 % difference between neighbours is 86 steps of the 1024-per-octave code, ~8.5
// bits instead of 16.
//
// The stream, in order:
//   per leaf (depth-first): its entry count n, as the residual from the previous leaf's count;
//     then its n increasing tags, each as its gap from the previous one (the first from -1),
//     minus one;
//   per incidence k, over the leaves holding an entry of k in leaf order, per wavelength l, the
//   entry e's value code c[e][l] and then its standard-error code s[e][l], each predicted from
//   N, the entries of k already coded in the leaves sharing a corner with e's (a leaf sharing an
//   edge counted twice: closer, so better correlated), or the previous entry of k when there is
//   none; means rounded half up in integers, so that reader and writer agree on every machine:
//     c[e][l] ~ c[e][l'] + mean_N (c[n][l] - c[n][l'])   l' < l the last wavelength with c != 0
//                                                         (the neighbours' spectrum shifted to
//                                                         this leaf's level: where the
//                                                         wavelengths share rays their ratio is
//                                                         nearly noise-free);
//     c[e][l] ~ mean_N c[n][l]                            without such an l';
//     s[e][l] ~ mean_N (s[n][l] + (c[e][l] - c[n][l]) / 2 + 1024 (d_e - d_n))
//       (a leaf average of N rays has sigma / f ~ 1 / sqrt(N), N ~ f Omega, and Omega ~ 4^-depth:
//       log2 sigma = log2 f / 2 - log2 Omega / 2 + const, in steps of 1/1024 octave);
//     s[e][l] ~ s[e][l'] + c[e][l] - c[e][l']             with no such neighbour (the relative
//                                                         error of another wavelength);
//   neighbours with a zero code left out of each mean, 32768 (the code of 1) with nothing to go
//   on, predictions clamped to [0, 65535]. A code is written as the symbol 0 when it is 0 (no ray
//   of that wavelength reached the leaf: common where ink absorbs) and zigzag(code - prediction)
//   + 1 otherwise. Each of the six kinds (counts, gaps, values and errors predicted with and
//   without another wavelength) adapts its own Rice parameter, zero symbols leaving it alone. A
//   symbol whose Rice quotient would reach 24 is written as 24 ones and then in 18 bits, so no
//   symbol costs more than 42.
// What is left is mostly the Monte Carlo noise itself, which no lossless code removes: on the
// analytic 24-incidence table of folio_table_bench (one wavelength, 100 000 rays per incidence,
// median relative error 5.6 %) a value costs 10.8 bits and an error 10.5, 2.1x less than versions
// 1 and 2 in all; on the demo's 8-wavelength coated sheet at 30 000 rays per incidence (median
// relative error 36 %, the wavelengths' noise independent) a value costs 11.5-12.6 bits, 1.5x less.
// Bits are packed LSB first; the stream is padded to a whole byte.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "folio/geodesic_dome.h"

namespace folio {

/// A dome's entries as a .gbrdf stores them: leaf l holds entries [leaf_begin[l],
/// leaf_begin[l + 1]), tags strictly increasing in each leaf, codes entry * W + wavelength.
struct EntryCodes {
    std::vector<uint32_t> leaf_begin;
    std::vector<uint16_t> tag;
    std::vector<uint16_t> value, stderr_;
};

/// The coded stream of e, the entries of `dome`'s leaves (W wavelengths, tags below
/// `incidences`; e consistent, as the writer checks first). By value: the traversal it shares
/// with the reader works on the arrays in place.
std::vector<uint8_t> encode_entry_codes(EntryCodes e, size_t W, size_t incidences, const GeodesicDome& dome);

/// Decodes `bytes` bytes of a stream for the leaves of `dome` holding `entries` entries; a stream that
/// does not decode to exactly that (truncated, a count, tag or code out of range, bytes left
/// over) is a folio::Error naming `where`. Allocates nothing before checking that the stream is
/// long enough to hold `entries` entries.
EntryCodes decode_entry_codes(const uint8_t* data, size_t bytes, const GeodesicDome& dome, size_t entries,
                              size_t W, size_t incidences, const std::string& where);

}  // namespace folio
