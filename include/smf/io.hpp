#pragma once
// io: the base utilities every layer may include: files written whole or not at all, byte order
// and CRC-32, file extensions as readers dispatch on them, JSON files read with one error wording,
// NPY arrays, the warning handler and the deterministic random generator.
#include "smf/io/atomic_file.hpp"
#include "smf/io/bytes.hpp"
#include "smf/io/file_extension.hpp"
#include "smf/io/npy.hpp"
#include "smf/io/read_json.hpp"
#include "smf/io/rng.hpp"
#include "smf/io/warning.hpp"
