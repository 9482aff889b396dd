#pragma once
// Points keyed over time (a source on footage, the tracked landmarks), stored flat: one array of times and one of
// points, the same number of points in every key. Footage tracked on every frame keys each of its 24 face features
// and its 68 landmarks once a frame, so the storage is the model's size for a long clip: 8 + 16 n bytes a key, with
// no allocation of its own (docs/performance.md, "Long clips").
#include "core/simplex.h"

#include <cstddef>
#include <iterator>
#include <span>
#include <vector>

namespace simplicia {

class PointKeys {
public:
    /// One key, viewed: its time and its points (valid until the keys change).
    struct Key {
        double t = 0.0;
        std::span<const Vec2> points;
    };

    class Iterator {
    public:
        using iterator_category = std::random_access_iterator_tag;
        using value_type = Key;
        using difference_type = std::ptrdiff_t;
        using pointer = void;
        using reference = Key;

        Iterator() = default;
        Iterator(const PointKeys* keys, std::size_t k)
            : m_keys(keys)
            , m_k(k)
        {}
        Key operator*() const { return (*m_keys)[m_k]; }
        Key operator[](difference_type d) const { return (*m_keys)[m_k + static_cast<std::size_t>(d)]; }
        Iterator& operator++()
        {
            ++m_k;
            return *this;
        }
        Iterator operator++(int)
        {
            Iterator old = *this;
            ++m_k;
            return old;
        }
        Iterator& operator--()
        {
            --m_k;
            return *this;
        }
        Iterator& operator+=(difference_type d)
        {
            m_k = static_cast<std::size_t>(static_cast<difference_type>(m_k) + d);
            return *this;
        }
        Iterator operator+(difference_type d) const { return Iterator(*this) += d; }
        Iterator operator-(difference_type d) const { return Iterator(*this) += -d; }
        difference_type operator-(const Iterator& o) const
        {
            return static_cast<difference_type>(m_k) - static_cast<difference_type>(o.m_k);
        }
        bool operator==(const Iterator& o) const { return m_k == o.m_k; }
        auto operator<=>(const Iterator& o) const { return m_k <=> o.m_k; }

    private:
        const PointKeys* m_keys = nullptr;
        std::size_t m_k = 0;
    };

    PointKeys() = default;

    std::size_t size() const { return m_times.size(); }
    bool empty() const { return m_times.empty(); }
    /// Points in each key (0 while there is no key).
    std::size_t pointsPerKey() const { return m_perKey; }
    double time(std::size_t k) const { return m_times[k]; }
    std::span<const Vec2> points(std::size_t k) const { return {m_points.data() + k * m_perKey, m_perKey}; }
    std::span<Vec2> points(std::size_t k) { return {m_points.data() + k * m_perKey, m_perKey}; }
    /// Key k's points as a vector of their own.
    std::vector<Vec2> pointsCopy(std::size_t k) const;
    Key operator[](std::size_t k) const { return {m_times[k], points(k)}; }
    Key front() const { return (*this)[0]; }
    Key back() const { return (*this)[size() - 1]; }
    Iterator begin() const { return {this, 0}; }
    Iterator end() const { return {this, size()}; }

    /// Room for `keys` keys of `pointsPerKey` points.
    void reserve(std::size_t keys, std::size_t pointsPerKey);
    /// Appends a key. The caller keeps the times strictly increasing and gives every key as many points as the
    /// first (the loader checks both before it appends); a key of another count is a programming error (asserted).
    void push(double t, std::span<const Vec2> points);
    /// Inserts a key before key `at` (at = size() appends), under the same rules.
    void insert(std::size_t at, double t, std::span<const Vec2> points);
    void clear();

    /// The index of the first key after t (size() when none is).
    std::size_t after(double t) const;
    /// The points at t: linear between keys, held before the first and after the last. Empty when there is no key.
    std::vector<Vec2> at(double t) const;

    bool operator==(const PointKeys&) const = default;

private:
    std::size_t m_perKey = 0;
    std::vector<double> m_times;
    std::vector<Vec2> m_points;
};

} // namespace simplicia
