// Empty: the translation unit that hosts the tests' precompiled header (tests/CMakeLists.txt).
