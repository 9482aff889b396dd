#include "core/project_json.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace simplicia::project_json {

namespace {

bool isPlainKey(std::string_view key)
{
    if (key.empty()) {
        return false;
    }
    return std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

} // namespace

void failAt(const std::string& path, std::string what)
{
    throw Failure{path, std::move(what)};
}

std::string quote(std::string_view s)
{
    return Json(std::string(s)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string shortDump(const Json& j)
{
    std::string s = j.dump(-1, ' ', true, Json::error_handler_t::replace);
    if (s.size() > 40) {
        s.resize(37);
        s += "...";
    }
    return s;
}

Json jsonNumber(double v)
{
    if (std::isfinite(v) && v == std::trunc(v) && std::abs(v) <= kMaxExactInteger) {
        return Json(static_cast<std::int64_t>(v));
    }
    return Json(v);
}

std::string formatNumber(double v)
{
    if (std::isnan(v)) {
        return "nan";
    }
    if (std::isinf(v)) {
        return v > 0 ? "inf" : "-inf";
    }
    return jsonNumber(v).dump();
}

std::string childPath(const std::string& path, std::string_view key)
{
    if (isPlainKey(key)) {
        return path.empty() ? std::string(key) : path + "." + std::string(key);
    }
    return path + "[" + quote(key) + "]";
}

std::string indexPath(const std::string& path, std::size_t i)
{
    return path + "[" + std::to_string(i) + "]";
}

std::string typeName(const Json& j)
{
    if (j.is_null()) {
        return "null";
    }
    const std::string name = j.type_name();
    return (name == "array" || name == "object") ? "an " + name : "a " + name;
}

const Json& objectAt(const Json& j, const std::string& path)
{
    if (!j.is_object()) {
        failAt(path, "must be an object, not " + typeName(j));
    }
    return j;
}

const Json& arrayAt(const Json& j, const std::string& path)
{
    if (!j.is_array()) {
        failAt(path, "must be an array, not " + typeName(j));
    }
    return j;
}

const Json* find(const Json& obj, const char* key)
{
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

const Json& required(const Json& obj, const std::string& path, const char* key)
{
    const Json* j = find(obj, key);
    if (j == nullptr) {
        failAt(childPath(path, key), "required field is missing");
    }
    return *j;
}

void checkFields(const Json& obj, const std::string& path, std::initializer_list<const char*> allowed)
{
    for (const auto& item : obj.items()) {
        const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return item.key() == a; });
        if (!known) {
            failAt(path, "unknown field " + quote(item.key()) + " (expected " + joinNames(allowed) + ")");
        }
    }
}

double numberAt(const Json& j, const std::string& path)
{
    if (!j.is_number()) {
        failAt(path, "must be a number, not " + typeName(j));
    }
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
        failAt(path, "is not a finite number (" + formatNumber(v) + ")");
    }
    return v;
}

std::int64_t integerAt(const Json& j, const std::string& path)
{
    if (j.is_number_unsigned()) {
        const auto u = j.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(kMaxExactInteger)) {
            failAt(path, "integer " + j.dump() + " is out of range");
        }
        return static_cast<std::int64_t>(u);
    }
    if (j.is_number_integer()) {
        const auto v = j.get<std::int64_t>();
        if (std::abs(static_cast<double>(v)) > kMaxExactInteger) {
            failAt(path, "integer " + j.dump() + " is out of range");
        }
        return v;
    }
    const double v = numberAt(j, path);
    if (v != std::trunc(v)) {
        failAt(path, "must be an integer, not " + formatNumber(v));
    }
    if (std::abs(v) > kMaxExactInteger) {
        failAt(path, "integer " + formatNumber(v) + " is out of range");
    }
    return static_cast<std::int64_t>(v);
}

const std::string& stringAt(const Json& j, const std::string& path)
{
    if (!j.is_string()) {
        failAt(path, "must be a string, not " + typeName(j));
    }
    return j.get_ref<const std::string&>();
}

const std::string& nonEmptyStringAt(const Json& j, const std::string& path)
{
    const std::string& s = stringAt(j, path);
    if (s.empty()) {
        failAt(path, "must not be empty");
    }
    return s;
}

Vec2 coordinateAt(const Json& j, const std::string& path)
{
    if (!j.is_array() || j.size() != 2) {
        failAt(path, "must be a coordinate [x, y], not " + shortDump(j));
    }
    Vec2 v;
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string p = indexPath(path, i);
        const double c = numberAt(j[i], p);
        if (std::abs(c) > kMaxCoordinate) {
            failAt(p, formatNumber(c) + " is beyond the coordinate limit of 1e9 px");
        }
        v[static_cast<glm::length_t>(i)] = c;
    }
    return v;
}

bool isPacked(const Json& j, std::uint8_t subtype)
{
    return j.is_binary() && j.get_binary().has_subtype() && j.get_binary().subtype() == subtype;
}

std::vector<double> packedValues(const Json& j)
{
    const auto& bytes = j.get_binary();
    std::vector<double> out(bytes.size() / sizeof(double));
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(double));
    return out;
}

Json packValues(std::span<const double> values, std::uint8_t subtype)
{
    std::vector<std::uint8_t> bytes(values.size() * sizeof(double));
    std::memcpy(bytes.data(), values.data(), bytes.size());
    return Json::binary(std::move(bytes), subtype);
}

namespace {

Vec2 checkedCoordinate(Vec2 v, const std::string& path)
{
    for (glm::length_t i = 0; i < 2; ++i) {
        if (std::abs(v[i]) > kMaxCoordinate) {
            failAt(indexPath(path, static_cast<std::size_t>(i)),
                   formatNumber(v[i]) + " is beyond the coordinate limit of 1e9 px");
        }
    }
    return v;
}

std::size_t pointCount(const Json& j, const std::string& path)
{
    if (isPacked(j, kPackedPoints)) {
        return j.get_binary().size() / (2 * sizeof(double));
    }
    return arrayAt(j, path).size();
}

} // namespace

std::vector<Vec2> pointListAt(const Json& j, const std::string& path)
{
    std::vector<Vec2> out;
    if (isPacked(j, kPackedPoints)) {
        const std::vector<double> v = packedValues(j);
        out.reserve(v.size() / 2);
        for (std::size_t i = 0; 2 * i + 1 < v.size(); ++i) {
            out.push_back(checkedCoordinate(Vec2(v[2 * i], v[2 * i + 1]), indexPath(path, i)));
        }
        return out;
    }
    arrayAt(j, path);
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
        out.push_back(coordinateAt(j[i], indexPath(path, i)));
    }
    return out;
}

std::vector<Vec2> verticesAt(const Json& j, const std::string& path, SimplexKind kind)
{
    const auto n = static_cast<std::size_t>(vertexCount(kind));
    if (const std::size_t got = pointCount(j, path); got != n) {
        failAt(path, "a " + std::string(simplexKindName(kind)) + " needs " + std::to_string(n) +
                         (n == 1 ? " vertex" : " vertices") + " [x, y], got " + std::to_string(got));
    }
    return pointListAt(j, path);
}

double timeAt(const Json& key, const std::string& path, std::size_t index, double previous)
{
    return checkedTime(numberAt(required(key, path, "t"), childPath(path, "t")), path, index, previous);
}

double checkedTime(double t, const std::string& path, std::size_t index, double previous)
{
    const std::string p = childPath(path, "t");
    if (t < 0.0) {
        failAt(p, "key time " + formatNumber(t) + " is negative (times are >= 0 seconds)");
    }
    if (index > 0 && !(t > previous)) {
        failAt(p, "key time " + formatNumber(t) + " is not after the previous key's " + formatNumber(previous) +
                      " (times must strictly increase)");
    }
    return t;
}

Interp interpAt(const Json& j, const std::string& path)
{
    const std::string& s = stringAt(j, path);
    for (Interp i : {Interp::Linear, Interp::Smooth, Interp::Ease, Interp::Hold}) {
        if (s == interpName(i)) {
            return i;
        }
    }
    failAt(path, "unknown interp " + quote(s) + " (expected linear, smooth, ease or hold)");
}

} // namespace simplicia::project_json
