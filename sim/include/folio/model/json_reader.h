#pragma once
// Strict, self-describing access to a JSON object of a model file. Every error names the file,
// the key path and what was expected; keys a reader never asked for are errors (finish()).
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace folio {

using Json = nlohmann::json;

/// Parses a JSON document; a syntax error names the file, line and column.
Json parse_json_file(const std::string& path);
Json parse_json_text(const std::string& text, const std::string& source_name);

class JsonReader {
  public:
    /// `object` must outlive the reader. `path` is its key path ("sample.components[2]").
    JsonReader(const Json& object, std::string file, std::string path);

    bool has(const std::string& key) const;
    const Json& raw(const std::string& key);  ///< marks the key used; throws when missing

    double number(const std::string& key);
    double number(const std::string& key, double fallback);
    /// A number > 0 (or >= 0 when allow_zero).
    double positive(const std::string& key, bool allow_zero = false);
    double positive(const std::string& key, double fallback, bool allow_zero = false);
    int64_t integer(const std::string& key, int64_t min_value, int64_t max_value);
    int64_t integer(const std::string& key, int64_t min_value, int64_t max_value, int64_t fallback);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key);
    std::string string(const std::string& key, const std::string& fallback);
    std::vector<double> numbers(const std::string& key, size_t min_count);
    JsonReader object(const std::string& key);
    std::vector<JsonReader> objects(const std::string& key);

    /// Throws on any key of the object that was not read.
    void finish() const;

    /// "file: path.key: what"
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    std::string where(const std::string& key = "") const;
    const std::string& file() const { return m_file; }
    const std::string& path() const { return m_path; }
    const Json& json() const { return *m_json; }

  private:
    const Json* m_json;
    std::string m_file, m_path;
    std::set<std::string> m_used;
};

}  // namespace folio
