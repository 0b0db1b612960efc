#include "folio/model/json_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "folio/error.h"

namespace folio {

namespace {

const char* type_name(const Json& j) {
    if (j.is_number()) return "a number";
    if (j.is_string()) return "a string";
    if (j.is_boolean()) return "a boolean";
    if (j.is_array()) return "an array";
    if (j.is_object()) return "an object";
    return "null";
}

}  // namespace

Json parse_json_text(const std::string& text, const std::string& source_name) {
    try {
        return Json::parse(text);
    } catch (const Json::parse_error& e) {
        // Byte offset -> line and column (1-based).
        size_t line = 1, column = 1;
        const size_t end = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
        for (size_t i = 0; i < end; ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        std::string what = e.what();
        const size_t colon = what.rfind(": ");
        if (colon != std::string::npos) what = what.substr(colon + 2);
        std::ostringstream os;
        os << source_name << ":" << line << ":" << column << ": malformed JSON: " << what;
        throw Error(os.str());
    } catch (const Json::exception& e) {  // e.g. a number too large for a double (1e309)
        std::string what = e.what();
        const size_t bracket = what.find("] ");
        if (bracket != std::string::npos) what = what.substr(bracket + 2);
        throw Error(source_name + ": malformed JSON: " + what);
    }
}

Json parse_json_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open file");
    std::ostringstream ss;
    ss << in.rdbuf();
    return parse_json_text(ss.str(), path);
}

JsonReader::JsonReader(const Json& object, std::string file, std::string path)
    : m_json(&object), m_file(std::move(file)), m_path(std::move(path)) {
    if (!object.is_object())
        throw Error(m_file + ": " + (m_path.empty() ? "the document" : m_path) +
                    ": expected an object, got " + type_name(object));
}

std::string JsonReader::where(const std::string& key) const {
    std::string p = m_path;
    if (!key.empty()) p = p.empty() ? key : p + "." + key;
    return m_file + ": " + (p.empty() ? "(top level)" : p);
}

void JsonReader::fail(const std::string& key, const std::string& what) const {
    throw Error(where(key) + ": " + what);
}

bool JsonReader::has(const std::string& key) const {
    return m_json->contains(key);
}

const Json& JsonReader::raw(const std::string& key) {
    if (!has(key)) fail(key, "missing required key");
    m_used.insert(key);
    return (*m_json)[key];
}

double JsonReader::number(const std::string& key) {
    const Json& j = raw(key);
    if (!j.is_number()) fail(key, std::string("expected a number, got ") + type_name(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "expected a finite number");
    return v;
}

double JsonReader::number(const std::string& key, double fallback) {
    return has(key) ? number(key) : fallback;
}

double JsonReader::positive(const std::string& key, bool allow_zero) {
    const double v = number(key);
    if (allow_zero ? v < 0 : v <= 0) {
        std::ostringstream os;
        os << "expected a number " << (allow_zero ? ">= 0" : "> 0") << ", got " << v;
        fail(key, os.str());
    }
    return v;
}

double JsonReader::positive(const std::string& key, double fallback, bool allow_zero) {
    return has(key) ? positive(key, allow_zero) : fallback;
}

int64_t JsonReader::integer(const std::string& key, int64_t min_value, int64_t max_value) {
    const Json& j = raw(key);
    if (!j.is_number()) fail(key, std::string("expected an integer, got ") + type_name(j));
    const double v = j.get<double>();
    if (!std::isfinite(v) || std::floor(v) != v) fail(key, "expected an integer, got " + j.dump());
    if (v < static_cast<double>(min_value) || v > static_cast<double>(max_value)) {
        std::ostringstream os;
        os << "expected an integer in [" << min_value << ", " << max_value << "], got " << j.dump();
        fail(key, os.str());
    }
    return static_cast<int64_t>(v);
}

int64_t JsonReader::integer(const std::string& key, int64_t min_value, int64_t max_value, int64_t fallback) {
    return has(key) ? integer(key, min_value, max_value) : fallback;
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const Json& j = raw(key);
    if (!j.is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(j));
    return j.get<bool>();
}

std::string JsonReader::string(const std::string& key) {
    const Json& j = raw(key);
    if (!j.is_string()) fail(key, std::string("expected a string, got ") + type_name(j));
    return j.get<std::string>();
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) {
    return has(key) ? string(key) : fallback;
}

std::vector<double> JsonReader::numbers(const std::string& key, size_t min_count) {
    const Json& j = raw(key);
    if (!j.is_array()) fail(key, std::string("expected an array of numbers, got ") + type_name(j));
    if (j.size() < min_count) fail(key, "expected at least " + std::to_string(min_count) + " numbers");
    std::vector<double> out;
    for (size_t i = 0; i < j.size(); ++i) {
        if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
            fail(key + "[" + std::to_string(i) + "]",
                 std::string("expected a number, got ") + type_name(j[i]));
        out.push_back(j[i].get<double>());
    }
    return out;
}

JsonReader JsonReader::object(const std::string& key) {
    const Json& j = raw(key);
    if (!j.is_object()) fail(key, std::string("expected an object, got ") + type_name(j));
    return JsonReader(j, m_file, m_path.empty() ? key : m_path + "." + key);
}

std::vector<JsonReader> JsonReader::objects(const std::string& key) {
    const Json& j = raw(key);
    if (!j.is_array()) fail(key, std::string("expected an array of objects, got ") + type_name(j));
    std::vector<JsonReader> out;
    for (size_t i = 0; i < j.size(); ++i) {
        const std::string p = (m_path.empty() ? key : m_path + "." + key) + "[" + std::to_string(i) + "]";
        if (!j[i].is_object())
            throw Error(m_file + ": " + p + ": expected an object, got " + type_name(j[i]));
        out.emplace_back(j[i], m_file, p);
    }
    return out;
}

void JsonReader::finish() const {
    for (auto it = m_json->begin(); it != m_json->end(); ++it) {
        if (!m_used.count(it.key())) fail(it.key(), "unknown key");
    }
}

}  // namespace folio
