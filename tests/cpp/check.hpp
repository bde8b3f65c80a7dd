// itsph — the C++ unit tests' harness: CHECK macros that count failures, and a runner.
//
// No test framework is downloaded: a failed CHECK prints file, line, the expression
// and the values, and the test goes on; run_tests() returns the process exit status
// (0 only when every check of every test held), which is all ctest reads.
#pragma once

#include <cmath>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <sstream>
#include <string>

namespace itsph_test {

/// Failed checks so far, over all tests of the executable.
inline int& failures() {
    static int count = 0;
    return count;
}

inline void fail(const char* file, int line, const std::string& what) {
    ++failures();
    std::fprintf(stderr, "%s:%d: FAILED %s\n", file, line, what.c_str());
}

template <class A, class B>
std::string pair_text(const char* expr, const A& a, const B& b) {
    std::ostringstream o;
    o.precision(17);
    o << expr << " (" << a << " vs " << b << ")";
    return o.str();
}

struct Test {
    const char* name;
    void (*run)();
};

/// Run every test (an exception fails it), print one line per test, return the exit status.
inline int run_tests(std::initializer_list<Test> tests) {
    for (const Test& t : tests) {
        const int before = failures();
        try {
            t.run();
        } catch (const std::exception& e) {
            fail(__FILE__, __LINE__, std::string(t.name) + " threw: " + e.what());
        }
        std::printf("%s %s\n", failures() == before ? "ok  " : "FAIL", t.name);
    }
    std::printf("%d failed check(s)\n", failures());
    return failures() == 0 ? 0 : 1;
}

}  // namespace itsph_test

/// The condition holds.
#define CHECK(cond) \
    do { \
        if (!(cond)) ::itsph_test::fail(__FILE__, __LINE__, #cond); \
    } while (0)

/// a == b (exactly), both values printed on failure.
#define CHECK_EQ(a, b) \
    do { \
        const auto& check_a_ = (a); \
        const auto& check_b_ = (b); \
        if (!(check_a_ == check_b_)) ::itsph_test::fail(__FILE__, __LINE__, ::itsph_test::pair_text(#a " == " #b, check_a_, check_b_)); \
    } while (0)

/// |a − b| ≤ tol · |b| (relative to the expected value b).
#define CHECK_REL(a, b, tol) \
    do { \
        const double check_a_ = (a); \
        const double check_b_ = (b); \
        if (!(std::abs(check_a_ - check_b_) <= (tol) * std::abs(check_b_))) \
            ::itsph_test::fail(__FILE__, __LINE__, ::itsph_test::pair_text(#a " ~ " #b, check_a_, check_b_)); \
    } while (0)
