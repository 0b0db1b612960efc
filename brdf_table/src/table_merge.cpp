#include "folio/table_merge.h"

#include <cmath>

#include "folio/error.h"

namespace folio {

namespace {

// The union of two trees: split wherever either is split.
GeodesicDome union_tree(const GeodesicDome& a, const GeodesicDome& b) {
    GeodesicDome u(0);
    struct Item {
        int32_t na, nb, nu;
    };
    std::vector<Item> stack;
    for (int32_t r = 0; r < 20; ++r)
        stack.push_back({r, r, r});
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const bool sa = it.na >= 0 && a.nodes()[it.na].children[0] >= 0;
        const bool sb = it.nb >= 0 && b.nodes()[it.nb].children[0] >= 0;
        if (!sa && !sb) continue;
        u.split(it.nu);
        for (int k = 0; k < 4; ++k)
            stack.push_back({sa ? a.nodes()[it.na].children[k] : -1, sb ? b.nodes()[it.nb].children[k] : -1,
                             u.nodes()[it.nu].children[k]});
    }
    u.renumber_leaves_depth_first();
    return u;
}

TaggedDome merge_dome(const TaggedDome& a, const TaggedDome& b, const std::vector<double>& wa,
                      const std::vector<double>& wb, size_t W, size_t I) {
    TaggedDome m;
    m.dome = union_tree(a.dome, b.dome);
    m.leaf_begin.assign(static_cast<size_t>(m.dome.leaf_count()) + 1, 0);
    for (int32_t l = 0; l < m.dome.leaf_count(); ++l) {
        const Vec3 c = m.dome.centre(l);
        const int32_t la = a.dome.locate(c), lb = b.dome.locate(c);
        for (size_t k = 0; k < I; ++k) {
            const int64_t ea = a.find(la, static_cast<uint16_t>(k)),
                          eb = b.find(lb, static_cast<uint16_t>(k));
            if (ea < 0 && eb < 0) continue;
            m.tag.push_back(static_cast<uint16_t>(k));
            for (size_t w = 0; w < W; ++w) {
                const double fa = ea >= 0 ? a.value[static_cast<size_t>(ea) * W + w] : 0.0;
                const double fb = eb >= 0 ? b.value[static_cast<size_t>(eb) * W + w] : 0.0;
                const double sa = ea >= 0 ? a.stderr_[static_cast<size_t>(ea) * W + w] : 0.0;
                const double sb = eb >= 0 ? b.stderr_[static_cast<size_t>(eb) * W + w] : 0.0;
                m.value.push_back(wa[k] * fa + wb[k] * fb);
                m.stderr_.push_back(std::hypot(wa[k] * sa, wb[k] * sb));
            }
        }
        m.leaf_begin[static_cast<size_t>(l) + 1] = static_cast<uint32_t>(m.tag.size());
    }
    return m;
}

}  // namespace

TableData merge_tables(const TableData& a, const TableData& b) {
    const std::string why = "cannot merge tables of different models: ";
    if ((a.back != nullptr) != (b.back != nullptr)) throw Error(why + "one is two-sided, the other not");
    if (a.wavelengths_nm != b.wavelengths_nm) throw Error(why + "the wavelengths differ");
    if (a.incidences.size() != b.incidences.size()) throw Error(why + "the incidences differ");
    if (a.polarization != b.polarization) throw Error(why + "the polarisations differ");
    if (a.isotropic != b.isotropic || a.has_transmission != b.has_transmission)
        throw Error(why + "one is isotropic or has transmission and the other not");
    const size_t W = a.wavelength_count(), I = a.incidences.size();
    TableData m = a;
    m.max_depth = std::max(a.max_depth, b.max_depth);
    std::vector<double> wa(I), wb(I);
    for (size_t k = 0; k < I; ++k) {
        const TableIncidence &ia = a.incidences[k], &ib = b.incidences[k];
        if (ia.theta_deg != ib.theta_deg || ia.phi_deg != ib.phi_deg)
            throw Error(why + "the incidences differ");
        const double n = static_cast<double>(ia.rays) + static_cast<double>(ib.rays);
        wa[k] = n > 0 ? static_cast<double>(ia.rays) / n : 0.5;
        wb[k] = 1 - wa[k];
        TableIncidence& im = m.incidences[k];
        im.rays = ia.rays + ib.rays;
        for (size_t w = 0; w < W; ++w) {
            im.albedo[w] = wa[k] * ia.albedo[w] + wb[k] * ib.albedo[w];
            im.albedo_stderr[w] = std::hypot(wa[k] * ia.albedo_stderr[w], wb[k] * ib.albedo_stderr[w]);
            im.transmittance[w] = wa[k] * ia.transmittance[w] + wb[k] * ib.transmittance[w];
            im.transmittance_stderr[w] =
                std::hypot(wa[k] * ia.transmittance_stderr[w], wb[k] * ib.transmittance_stderr[w]);
        }
    }
    m.reflection = merge_dome(a.reflection, b.reflection, wa, wb, W, I);
    if (a.has_transmission) m.transmission = merge_dome(a.transmission, b.transmission, wa, wb, W, I);
    if (a.back) m.back = std::make_shared<const TableData>(merge_tables(*a.back, *b.back));
    return m;
}

}  // namespace folio
