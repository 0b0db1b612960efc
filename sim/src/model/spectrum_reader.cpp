#include "folio/model/spectrum_reader.h"

#include <vector>

namespace folio {

namespace {

bool allowed_value(double v, SpectrumValues allowed) {
    switch (allowed) {
    case SpectrumValues::Positive:
        return v > 0;
    case SpectrumValues::NonNegative:
        return v >= 0;
    default:
        return v == v;  // not NaN
    }
}

const char* allowed_text(SpectrumValues allowed) {
    switch (allowed) {
    case SpectrumValues::Positive:
        return "> 0";
    case SpectrumValues::NonNegative:
        return ">= 0";
    default:
        return "a number";
    }
}

}  // namespace

SpectralCurve parse_spectrum(JsonReader& r, const std::string& key, const std::string& value_key,
                             SpectrumValues allowed) {
    const Json& j = r.raw(key);
    if (j.is_number()) {
        const double v = r.number(key);
        if (!allowed_value(v, allowed))
            r.fail(key, std::string("expected a number ") + allowed_text(allowed) + ", got " + j.dump());
        return SpectralCurve(v);
    }
    if (!j.is_object())
        r.fail(key, "expected a number or a spectral table {\"nm\": [...], \"" + value_key + "\": [...]}");
    JsonReader table = r.object(key);
    std::vector<double> nm = table.numbers("nm", 1);
    std::vector<double> values = table.numbers(value_key, 1);
    table.finish();
    for (double v : values)
        if (!allowed_value(v, allowed))
            r.fail(key, std::string("spectral values must be ") + allowed_text(allowed));
    return SpectralCurve(std::move(nm), std::move(values), r.where(key));
}

}  // namespace folio
