#pragma once
// The .gbrdf file (docs/table-format.md): a tagged-incidence geodesic BRDF table.
//
// Layout, little-endian, version 1:
//   header (68 bytes): magic "FOLIOGBR", u32 version, u32 flags (bit 0 isotropic, bit 1
//     transmission, bit 2 isotropy assumed by the user rather than given by the sample, bits 8-9
//     polarisation 0 unpolarised / 1 s / 2 p), u32 wavelengths W,
//     u32 incidences I, then for the reflection and the transmission dome u32 nodes, u32 leaves,
//     u32 entries; u32 name bytes, u32 max_depth, u64 seed, u32 reserved
//   name (UTF-8), wavelengths (f64 x W)
//   per incidence: f64 theta_deg, f64 phi_deg, u64 rays, f32 albedo[W], f32 albedo_stderr[W],
//     f32 transmittance[W], f32 transmittance_stderr[W]
//   per dome (reflection, then transmission if flagged): split bits (one per node, depth-first,
//     packed LSB first), u16 entries per leaf [leaves], u16 incidence tag [entries] (strictly
//     increasing within a leaf), u16 value code [entries x W], u16 stderr code [entries x W]
//     (LogQuantizer: relative error <= 3.4e-4)
//   version 2 only (flag bit 3, a two-sided sheet): u64 B, then B bytes: the back side, itself a
//     complete version-1 encoding (its own header, domes and checksum) in the frame of the sheet
//     turned over (conventions.h, flip_side), with the front's wavelengths and polarisation
//   u32 CRC-32 of all the bytes before it.
// Version 3 is versions 1 and 2 with each dome's u16 entries per leaf, tags, value codes and stderr
// codes replaced by u32 B and B bytes of their lossless coding (entry_coding.h); the back side
// (flag bit 3) is then a complete one-sided version-3 encoding. Its decoded table is bit for bit
// the version-1/2 table. TableData::layout chooses: Coded (version 3, the default) or Plain
// (version 1, or 2 with a back side, for readers of those versions).
// A value is the BRDF (1/sr, no cosine) averaged over the leaf facet, in the specular-aligned
// frame of its incidence tag (frame.h); its stderr is the Monte Carlo standard error.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "folio/geodesic_dome.h"
#include "folio/polarization.h"
#include "folio/spectrum.h"

namespace folio {

inline constexpr uint32_t kGbrdfVersion = 3;  ///< the newest this code reads and writes
inline constexpr uint32_t kGbrdfMaxIncidences = 4096;
inline constexpr int kGbrdfMaxDepth = 10;

struct TableIncidence {
    double theta_deg = 0, phi_deg = 0;
    uint64_t rays = 0;
    std::vector<double> albedo, albedo_stderr, transmittance, transmittance_stderr;
};

/// A dome whose leaves hold values tagged by incidence.
struct TaggedDome {
    GeodesicDome dome{0};              ///< leaves numbered depth-first
    std::vector<uint32_t> leaf_begin;  ///< entries of leaf l: [leaf_begin[l], leaf_begin[l+1])
    std::vector<uint16_t> tag;         ///< incidence index of each entry
    std::vector<double> value;         ///< entry * W + wavelength, BRDF in 1/sr
    std::vector<double> stderr_;       ///< entry * W + wavelength

    size_t entries() const { return tag.size(); }
    /// Entry of (leaf, incidence), or -1 when no ray of that incidence reached the leaf.
    int64_t find(int32_t leaf, uint16_t incidence) const;
};

/// How a file stores each dome's entries: as fixed-size arrays (versions 1 and 2) or coded
/// (version 3, entry_coding.h: the same codes in fewer bytes).
enum class GbrdfLayout { Plain, Coded };

/// The version a table of that layout is written as: 3 coded, else 2 with a back side, else 1.
inline uint32_t gbrdf_version(GbrdfLayout layout, bool has_back) {
    return layout == GbrdfLayout::Coded ? 3u : has_back ? 2u : 1u;
}

struct TableData {
    std::string name;
    uint64_t seed = 0;
    Polarization polarization = Polarization::Unpolarized;  ///< of the light simulated
    bool isotropic = true;
    bool isotropy_assumed = false;  ///< isotropic because the model said so (capture.assume_isotropic)
    bool has_transmission = false;
    int max_depth = 0;
    std::vector<double> wavelengths_nm;
    std::vector<TableIncidence> incidences;
    TaggedDome reflection, transmission;
    /// A two-sided sheet's back (reflection and transmission of light arriving from below), in
    /// the frame of the sheet turned over; null for a one-sided table. Never has a back itself.
    std::shared_ptr<const TableData> back;

    /// What the table is written as (a decoded table: what it was read from).
    GbrdfLayout layout = GbrdfLayout::Coded;

    size_t wavelength_count() const { return wavelengths_nm.size(); }
    /// The format version this table is written in (gbrdf_version).
    uint32_t format_version() const { return gbrdf_version(layout, back != nullptr); }
};

/// Serialises (validating as the reader would); throws folio::Error on impossible content.
std::vector<uint8_t> encode_gbrdf(const TableData& table);
/// Writes to a temporary file beside `path` and renames it into place.
void write_gbrdf(const TableData& table, const std::string& path);

/// Parses and validates bytes; `name` is used in errors. Checks every count against the bytes
/// present before allocating, the checksum, the tree, the tags and every value.
TableData decode_gbrdf(const uint8_t* data, size_t size, const std::string& name);
TableData read_gbrdf(const std::string& path);

}  // namespace folio
