// The test binaries' main (doctest's), with one listener: the tests' random inputs
// (support/random_tensor.hpp) are reseeded from each test case's name as it starts, so that a
// test's inputs do not depend on which tests ran before it (a filter, a new test, another order).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

namespace {

struct ReseedPerTestCase : doctest::IReporter {
  explicit ReseedPerTestCase(const doctest::ContextOptions&) {}
  void test_case_start(const doctest::TestCaseData& tc) override { smf::test::reseed(tc.m_name); }
  void test_case_reenter(const doctest::TestCaseData& tc) override { smf::test::reseed(tc.m_name); }  // each subcase's pass
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace

DOCTEST_REGISTER_LISTENER("reseed_per_test_case", 1, ReseedPerTestCase);
