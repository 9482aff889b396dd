#pragma once
// The one place Simplicia names std::expected. GCC 12's libstdc++ has <expected> in C++23 mode; clang 14 cannot
// see it (its __cpp_concepts is too old for libstdc++'s guard), so a clang build would put a shim here.
#include <expected>
#include <string>
#include <utility>

namespace simplicia {

/// An error a user can act on: one line naming where (file, JSON path) and what is wrong.
struct Error {
    std::string message;
};

template <class T>
using Expected = std::expected<T, Error>;

inline std::unexpected<Error> fail(std::string message)
{
    return std::unexpected<Error>(Error{std::move(message)});
}

} // namespace simplicia
