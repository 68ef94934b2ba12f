#pragma once
/// @file Library version.
#define EHCTL_VERSION_MAJOR 0
#define EHCTL_VERSION_MINOR 1
#define EHCTL_VERSION_PATCH 0
#define EHCTL_VERSION_STRING "0.1.0"
