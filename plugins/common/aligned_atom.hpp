#pragma once
// An atom's body copied out of a host's sequence into 8-byte-aligned storage, so that it can be
// read as the LV2 structs it holds: a sequence may be only four-byte aligned.
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <lv2/atom/atom.h>
#include <lv2/urid/urid.h>

namespace duet::plugins {

/// Storage holding an LV2_Atom of `type` and `size` followed by `body` (`size` bytes); read it
/// through aligned_atom_of().
inline std::vector<std::uint64_t> aligned_atom(LV2_URID type, const std::uint8_t* body,
                                               std::uint32_t size) {
    std::vector<std::uint64_t> storage((sizeof(LV2_Atom) + size + 7) / 8);
    auto* atom = reinterpret_cast<LV2_Atom*>(storage.data());
    *atom = {size, type};
    std::memcpy(atom + 1, body, size);
    return storage;
}

template <class Atom = LV2_Atom>
const Atom* aligned_atom_of(const std::vector<std::uint64_t>& storage) {
    return reinterpret_cast<const Atom*>(storage.data());
}

/// Storage holding an atom:Object (an atom of `type`, `size` bytes of `body`), read through
/// aligned_atom_of<LV2_Atom_Object>(); nullopt, with `problem` saying so, when `type` is not
/// `object_type` (the URID of atom:Object) or the body is too short for an object's.
inline std::optional<std::vector<std::uint64_t>> aligned_object(LV2_URID object_type, LV2_URID type,
                                                                const std::uint8_t* body,
                                                                std::uint32_t size,
                                                                std::string& problem) {
    if (type != object_type || size < sizeof(LV2_Atom_Object_Body)) {
        problem = "an atom that is not an object";
        return std::nullopt;
    }
    return aligned_atom(type, body, size);
}

} // namespace duet::plugins
