// cpp-httplib, included through here only: its <resolv.h> defines the macro _res, which breaks
// every Eigen header included after it (Eigen names parameters _res), so Eigen comes first.
#pragma once

// clang-format off
#include <Eigen/Core>
#include <httplib.h>
// clang-format on
