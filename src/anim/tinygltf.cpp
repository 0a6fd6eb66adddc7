// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// tinygltf's implementation, compiled once, with the settings of tinygltf_config.h.
#define TINYGLTF_IMPLEMENTATION
#include "anim/tinygltf_config.h"
