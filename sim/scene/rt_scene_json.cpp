// rt_scene_json.cpp - typed, path-aware access to a cJSON tree (see
// rt_scene_json.h).
#include "rt_scene_json.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unordered_set>

namespace rtsim {
namespace scene_json {

void fail(const std::string &pointer, const std::string &problem)
{
    throw SceneError((pointer.empty() ? std::string("top level") : pointer) + ": " + problem);
}

std::string child(const std::string &pointer, const std::string &key)
{
    std::string r = pointer + "/";
    for (char c : key) {
        if (c == '~') r += "~0";
        else if (c == '/') r += "~1";
        else r += c;
    }
    return r;
}

std::string child(const std::string &pointer, size_t index)
{
    return pointer + "/" + std::to_string(index);
}

std::string kind(const cJSON *v)
{
    if (cJSON_IsBool(v)) return "a boolean";
    if (cJSON_IsNull(v)) return "null";
    if (cJSON_IsString(v)) return "a string";
    if (cJSON_IsArray(v)) return "an array";
    if (cJSON_IsObject(v)) return "an object";
    if (cJSON_IsNumber(v)) return "a number";
    return "an invalid value";
}

std::string format_number(double v)
{
    char buf[64];
    for (int prec = 6; prec <= 17; prec++) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

size_t edit_distance(const std::string &a, const std::string &b)
{
    // Three rows of the optimal-string-alignment table: a transposition of
    // two neighbours ("materail") costs 1, like one substitution.
    const size_t n = b.size();
    std::vector<size_t> two(n + 1), one(n + 1), cur(n + 1);
    auto lc = [](char c) { return (char)std::tolower((unsigned char)c); };
    for (size_t j = 0; j <= n; j++) one[j] = j;
    for (size_t i = 1; i <= a.size(); i++) {
        cur[0] = i;
        for (size_t j = 1; j <= n; j++) {
            const bool same = lc(a[i - 1]) == lc(b[j - 1]);
            cur[j] = std::min({one[j] + 1, cur[j - 1] + 1, one[j - 1] + (same ? 0 : 1)});
            if (i > 1 && j > 1 && lc(a[i - 1]) == lc(b[j - 2]) && lc(a[i - 2]) == lc(b[j - 1]))
                cur[j] = std::min(cur[j], two[j - 2] + 1);
        }
        std::swap(two, one);
        std::swap(one, cur);
    }
    return one[n];
}

std::string closest(const std::string &word, const std::vector<std::string> &candidates)
{
    std::string best;
    size_t best_d = SIZE_MAX;
    for (const std::string &c : candidates) {
        size_t d = edit_distance(word, c);
        // At most 2 edits, and at most half of the candidate, so that "u"
        // does not suggest "v".
        if (d <= 2 && 2 * d <= c.size() && d < best_d) {
            best = c;
            best_d = d;
        }
    }
    return best;
}

void check_keys(const cJSON *obj, const std::string &pointer,
                const std::vector<std::string> &allowed, const std::string &what)
{
    std::unordered_set<std::string> seen;   // linear in the keys: an object may hold many materials
    for (const cJSON *a = obj->child; a; a = a->next) {
        const std::string key = a->string ? a->string : "";
        if (a->string && !seen.insert(key).second) fail(child(pointer, key), "duplicate key");
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
        std::string near = closest(key, allowed);
        if (!near.empty()) fail(child(pointer, key), "unknown key (did you mean " + near + "?)");
        std::string list;
        for (const std::string &k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail(child(pointer, key), "unknown key (" + what + " takes " + list + ")");
    }
}

const cJSON *member(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

const cJSON *required(const cJSON *obj, const std::string &pointer, const char *key)
{
    const cJSON *v = member(obj, key);
    if (!v) fail(child(pointer, key), "required key missing");
    return v;
}

void expect_object(const cJSON *v, const std::string &pointer)
{
    if (!cJSON_IsObject(v)) fail(pointer, "expected an object, got " + kind(v));
}

void expect_array(const cJSON *v, const std::string &pointer)
{
    if (!cJSON_IsArray(v)) fail(pointer, "expected an array, got " + kind(v));
}

double number(const cJSON *v, const std::string &pointer)
{
    if (!cJSON_IsNumber(v)) fail(pointer, "expected a number, got " + kind(v));
    // cJSON reads 1e999 as inf; JSON itself has no NaN or infinity.
    if (!std::isfinite(v->valuedouble)) fail(pointer, "not a finite number");
    return v->valuedouble;
}

float real32(const cJSON *v, const std::string &pointer)
{
    const double d = number(v, pointer);
    // FLT_MAX plus half an ulp and beyond round to infinity (and converting
    // them is undefined behaviour in C++); below, to a finite float.
    if (std::fabs(d) >= 0x1.ffffffp+127)
        fail(pointer, "out of binary32 range: " + format_number(d));
    return (float)d;
}

int64_t integer(const cJSON *v, const std::string &pointer, int64_t lo, int64_t hi)
{
    const double d = number(v, pointer);
    if (d != std::floor(d)) fail(pointer, "expected an integer, got " + format_number(d));
    if (d < (double)lo || d > (double)hi)
        fail(pointer, "out of range (" + std::to_string(lo) + ".." + std::to_string(hi) +
                          "): " + format_number(d));
    return (int64_t)d;
}

std::string string(const cJSON *v, const std::string &pointer)
{
    if (!cJSON_IsString(v)) fail(pointer, "expected a string, got " + kind(v));
    return v->valuestring;
}

void vec3(const cJSON *v, const std::string &pointer, float out[3])
{
    if (!cJSON_IsArray(v)) fail(pointer, "expected an array of 3 numbers, got " + kind(v));
    const int n = cJSON_GetArraySize(v);
    if (n != 3)
        fail(pointer, "expected an array of 3 numbers, got " + std::to_string(n) +
                          (n == 1 ? " element" : " elements"));
    int i = 0;
    for (const cJSON *e = v->child; e; e = e->next, i++) out[i] = real32(e, child(pointer, i));
}

}  // namespace scene_json
}  // namespace rtsim
