#include "folio/run/shard.h"

#include <algorithm>
#include <map>

#include "folio/error.h"
#include "folio/state_file.h"

namespace folio {
namespace {

const StateKind kShard{{'F', 'O', 'L', 'I', 'O', 'S', 'H', 'D'}, 2, "shard", "folio-table"};

/// What every shard of one capture must agree on, named for the message when one does not.
std::string mismatch(const ShardFile& a, const ShardFile& b) {
    if (a.capture.spec.count != b.capture.spec.count)
        return "it is share of " + std::to_string(b.capture.spec.count) + ", the first of " +
               std::to_string(a.capture.spec.count);
    if (a.capture.blocks_per_incidence != b.capture.blocks_per_incidence) return "its blocks differ";
    if (a.recipe.name != b.recipe.name || a.recipe.polarization != b.recipe.polarization ||
        a.recipe.isotropic != b.recipe.isotropic || a.recipe.isotropy_assumed != b.recipe.isotropy_assumed ||
        a.recipe.transmission != b.recipe.transmission)
        return "its table recipe differs";
    if (a.settings.max_depth != b.settings.max_depth || a.settings.base_depth != b.settings.base_depth ||
        a.settings.target_rel_error != b.settings.target_rel_error)
        return "its capture settings differ";
    if (a.wavelengths_nm != b.wavelengths_nm) return "its wavelengths differ";
    if (a.incidences_deg != b.incidences_deg) return "its incidences differ";
    if (a.capture.sides.size() != b.capture.sides.size()) return "its sides differ";
    for (size_t s = 0; s < a.capture.sides.size(); ++s) {
        const ShardSide &x = a.capture.sides[s], &y = b.capture.sides[s];
        if (x.reflection_splits != y.reflection_splits || x.transmission_splits != y.transmission_splits)
            return "its pilot refined other domes";
        if (x.modes != y.modes) return "its polarisation modes differ";
    }
    return "";
}

}  // namespace

ShardSpec parse_shard_spec(const std::string& text, const std::string& where) {
    const size_t slash = text.find('/');
    const auto fail = [&] {
        return Error(where + ": expected I/N with 1 <= I <= N (share I of N), got \"" + text + "\"");
    };
    if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw fail();
    const std::string i = text.substr(0, slash), n = text.substr(slash + 1);
    const auto digits = [](const std::string& s) {
        return s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (!digits(i) || !digits(n)) throw fail();
    ShardSpec spec{std::stoi(i) - 1, std::stoi(n)};
    if (spec.count < 1 || spec.index < 0 || spec.index >= spec.count) throw fail();
    return spec;
}

ShardFile shard_file(const Report& share, const ModelSpec& model, const CheckpointKey& key) {
    if (!share.shard) throw Error(model.name + ": the run is not a share of a capture (no --shard)");
    ShardFile f;
    f.key = key;
    f.capture = *share.shard;
    f.recipe = table_recipe(model, share.seed);
    f.settings = capture_settings(model);
    f.wavelengths_nm = model.wavelengths_nm;
    for (const Incidence& inc : model.incidences())
        f.incidences_deg.emplace_back(inc.theta_deg, inc.phi_deg);
    Json j = share.to_json();
    j.erase("incidences");
    j.erase("back_incidences");
    f.report_json = j.dump();
    return f;
}

void write_shard(const ShardFile& s, const std::string& path) {
    StateWriter w(kShard);
    put_capture_key(w, s.key);
    w.put<uint32_t>(static_cast<uint32_t>(s.capture.spec.index));
    w.put<uint32_t>(static_cast<uint32_t>(s.capture.spec.count));
    w.put<int64_t>(s.capture.blocks_per_incidence);
    w.put_string(s.recipe.name);
    w.put<int32_t>(static_cast<int32_t>(s.recipe.polarization));
    for (bool b : {s.recipe.isotropic, s.recipe.isotropy_assumed, s.recipe.transmission})
        w.put<uint8_t>(b ? 1 : 0);
    w.put<int32_t>(s.settings.max_depth);
    w.put<int32_t>(s.settings.base_depth);
    w.put<double>(s.settings.target_rel_error);
    w.put<uint32_t>(static_cast<uint32_t>(s.wavelengths_nm.size()));
    for (double l : s.wavelengths_nm)
        w.put<double>(l);
    w.put<uint32_t>(static_cast<uint32_t>(s.incidences_deg.size()));
    for (const auto& [theta, phi] : s.incidences_deg) {
        w.put<double>(theta);
        w.put<double>(phi);
    }
    w.put<uint32_t>(static_cast<uint32_t>(s.capture.sides.size()));
    for (const ShardSide& side : s.capture.sides) {
        w.put_bits(side.reflection_splits);
        w.put_bits(side.transmission_splits);
        w.put<uint32_t>(static_cast<uint32_t>(side.modes.size()));
        for (int32_t m : side.modes)
            w.put<int32_t>(m);
        w.put<uint32_t>(static_cast<uint32_t>(side.blocks.size()));
        for (const ShardBlock& b : side.blocks) {
            w.put<uint32_t>(b.incidence);
            w.put<uint32_t>(b.block);
            w.put_bytes(b.tally);
        }
    }
    w.put_string(s.report_json);
    w.write(path);
}

ShardFile read_shard(const std::string& path) {
    StateReader r(path, kShard);
    ShardFile s;
    s.key = get_capture_key(r);
    s.capture.spec.index = static_cast<int>(r.get<uint32_t>());
    s.capture.spec.count = static_cast<int>(r.get<uint32_t>());
    s.capture.blocks_per_incidence = r.get<int64_t>();
    if (s.capture.spec.count < 1 || s.capture.spec.index >= s.capture.spec.count ||
        s.capture.blocks_per_incidence < 1)
        throw Error(path + ": shard " + std::to_string(s.capture.spec.index + 1) + " of " +
                    std::to_string(s.capture.spec.count) + " with " +
                    std::to_string(s.capture.blocks_per_incidence) + " blocks per incidence is not a share");
    s.recipe.name = r.string();
    s.recipe.seed = s.key.seed;
    s.recipe.polarization = static_cast<Polarization>(r.get<int32_t>());
    s.recipe.isotropic = r.get<uint8_t>() != 0;
    s.recipe.isotropy_assumed = r.get<uint8_t>() != 0;
    s.recipe.transmission = r.get<uint8_t>() != 0;
    s.settings.max_depth = r.get<int32_t>();
    s.settings.base_depth = r.get<int32_t>();
    s.settings.target_rel_error = r.get<double>();
    s.settings.transmission = s.recipe.transmission;
    s.wavelengths_nm.resize(r.get<uint32_t>());
    for (double& l : s.wavelengths_nm)
        l = r.get<double>();
    const uint32_t incidences = r.get<uint32_t>();
    if (incidences > r.remaining() / 16) throw Error(path + ": shard truncated in its incidences");
    s.incidences_deg.resize(incidences);
    for (auto& [theta, phi] : s.incidences_deg) {
        theta = r.get<double>();
        phi = r.get<double>();
    }
    s.capture.sides.resize(r.get<uint32_t>());
    if (s.capture.sides.empty() || s.capture.sides.size() > 2)
        throw Error(path + ": a shard holds one or two sides, this one " +
                    std::to_string(s.capture.sides.size()));
    for (ShardSide& side : s.capture.sides) {
        side.reflection_splits = r.bits();
        side.transmission_splits = r.bits();
        side.modes.resize(r.get<uint32_t>());
        if (side.modes.size() != s.incidences_deg.size())
            throw Error(path + ": the shard's polarisation modes do not match its incidences");
        for (int32_t& m : side.modes)
            m = r.get<int32_t>();
        const uint32_t blocks = r.get<uint32_t>();
        if (blocks > r.remaining() / 16) throw Error(path + ": shard truncated in its blocks");
        side.blocks.resize(blocks);
        for (ShardBlock& b : side.blocks) {
            b.incidence = r.get<uint32_t>();
            b.block = r.get<uint32_t>();
            b.tally = r.bytes();
        }
    }
    s.report_json = r.string();
    if (r.remaining() != 0)
        throw Error(path + ": " + std::to_string(r.remaining()) + " bytes after the shard's report");
    return s;
}

bool is_shard_file(const std::string& path) {
    return is_state_file(path, kShard);
}

Report merge_shards(const std::vector<std::string>& paths) {
    if (paths.empty()) throw Error("merge: no shard files given");
    std::vector<ShardFile> shards;
    for (const std::string& p : paths)
        shards.push_back(read_shard(p));
    const ShardFile& first = shards.front();
    const int count = first.capture.spec.count;
    std::vector<int> file_of(static_cast<size_t>(count), -1);  // share -> index into shards
    for (size_t k = 0; k < shards.size(); ++k) {
        const ShardFile& s = shards[k];
        check_capture_key(s.key, first.key, paths[k], "shard", "the first shard",
                          "merge the shards of one capture");
        const std::string why = mismatch(first, s);
        if (!why.empty()) throw Error(paths[k] + ": not a share of the capture of " + paths[0] + ": " + why);
        int& slot = file_of[static_cast<size_t>(s.capture.spec.index)];
        if (slot >= 0)
            throw Error(paths[k] + ": share " + std::to_string(s.capture.spec.index + 1) + " of " +
                        std::to_string(count) + " is given twice (also " + paths[static_cast<size_t>(slot)] +
                        ")");
        slot = static_cast<int>(k);
    }
    for (int i = 0; i < count; ++i)
        if (file_of[static_cast<size_t>(i)] < 0)
            throw Error("merge: share " + std::to_string(i + 1) + " of " + std::to_string(count) +
                        " is missing (" + std::to_string(shards.size()) + " shard files given)");

    const Json sj = Json::parse(first.report_json);
    Report report;
    report.model_name = first.recipe.name;
    report.wavelengths_nm = first.wavelengths_nm;
    report.seed = first.key.seed;
    report.ranks = count;
    report.stop_when = sj.value("stop_when", std::string("rays"));
    report.threads = sj.value("threads", 1);
    report.primitives = sj.value("primitives", size_t{0});
    report.z_top_um = sj.value("sample_height_um", 0.0);
    report.build_seconds = sj.value("build_seconds", 0.0);
    report.components = sj.value("components", Json::array());
    report.sheet = sj.value("sheet", Json::object());
    if (sj.contains("transport")) report.dispersive = sj.at("transport").value("dispersive", false);
    if (sj.contains("table")) {
        const Json& t = sj.at("table");
        report.pilot_rays_per_incidence = t.value("pilot_rays_per_incidence", int64_t{0});
        report.pilot_seconds = t.value("pilot_seconds", 0.0);
        report.refine_seconds = t.value("refine_seconds", 0.0);
    }
    for (const ShardFile& s : shards)
        report.seconds = std::max(report.seconds, Json::parse(s.report_json).value("seconds", 0.0));

    const int W = static_cast<int>(first.wavelengths_nm.size());
    const int64_t B = first.capture.blocks_per_incidence;
    for (size_t side = 0; side < first.capture.sides.size(); ++side) {
        const ShardSide& fs = first.capture.sides[side];
        TableBuilder builder(first.wavelengths_nm, first.incidences_deg, first.settings);
        builder.set_domes(
            GeodesicDome::from_split_bits(fs.reflection_splits, first.settings.max_depth, paths[0]),
            GeodesicDome::from_split_bits(fs.transmission_splits, first.settings.max_depth, paths[0]));
        // Where each share's blocks are: (incidence, block) -> its tally bytes.
        std::map<std::pair<uint32_t, uint32_t>, const ShardBlock*> blocks;
        for (size_t k = 0; k < shards.size(); ++k)
            for (const ShardBlock& b : shards[k].capture.sides[side].blocks) {
                const int64_t unit = static_cast<int64_t>(b.incidence) * B + b.block;
                if (b.incidence >= first.incidences_deg.size() || b.block >= B ||
                    unit % count != shards[k].capture.spec.index ||
                    !blocks.emplace(std::pair{b.incidence, b.block}, &b).second)
                    throw Error(paths[k] + ": block " + std::to_string(b.block) + " of incidence " +
                                std::to_string(b.incidence) + " is not this share's");
            }
        std::vector<IncidenceResult> results;
        for (size_t i = 0; i < first.incidences_deg.size(); ++i) {
            IncidenceResult r;
            r.incidence.theta_deg = first.incidences_deg[i].first;
            r.incidence.phi_deg = first.incidences_deg[i].second;
            r.mode = static_cast<PolarizationMode>(fs.modes[i]);
            const auto tally = [&] {
                DomeCapture top{&builder.dome(false), builder.frame(i, false)}, bottom;
                if (first.recipe.transmission) bottom = {&builder.dome(true), builder.frame(i, true)};
                return IncidenceTally(W, top, bottom);
            };
            r.tally = tally();
            for (int64_t b = 0; b < B; ++b) {
                const auto at = blocks.find({static_cast<uint32_t>(i), static_cast<uint32_t>(b)});
                const std::string& owner = paths[static_cast<size_t>(
                    file_of[static_cast<size_t>((static_cast<int64_t>(i) * B + b) % count)])];
                if (at == blocks.end())
                    throw Error(owner + ": block " + std::to_string(b) + " of incidence " +
                                std::to_string(i) + " is missing from this share");
                IncidenceTally t = tally();
                if (!t.load(at->second->tally.data(), at->second->tally.size()))
                    throw Error(owner + ": block " + std::to_string(b) + " of incidence " +
                                std::to_string(i) + " does not fit the capture's domes");
                r.tally.merge(t);
            }
            report.rays += r.tally.rays();
            report.segments += r.tally.segments();
            results.push_back(std::move(r));
        }
        TableData table = finish_side(builder, results, first.recipe, report.dropped_energy);
        if (side == 0) {
            report.table = std::move(table);
            report.incidences = std::move(results);
        } else {
            report.table->back = std::make_shared<const TableData>(std::move(table));
            report.back_incidences = std::move(results);
        }
    }
    return report;
}

}  // namespace folio
