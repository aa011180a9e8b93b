// The source of cdhm_test_pch (tests/CMakeLists.txt): a target whose only product is the
// precompiled header every test target reuses.
