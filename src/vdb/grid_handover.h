#pragma once
/// @file grid_handover.h
/// @brief Handing the grids a reader child has read to zeta through a memory file, so that
/// a .vdb file is parsed once: the child parses, zeta copies the nodes in.

#include <openvdb/openvdb.h>

namespace zeta {

/// @brief Write @a grids to the file @a fd (a memfd, at offset 0) for readHandOver.
/// @details Float, double, vec3s and vec3d grids go node by node, their leaf values raw;
/// the rest (and every grid's metadata, transform and background) as OpenVDB's stream.
/// The result is meant for this build of zeta on this machine only (native layout).
/// @throw std::runtime_error if the file cannot be written (e.g. out of memory).
void writeHandOver(const openvdb::GridPtrVec& grids, int fd);

/// @brief The grids writeHandOver wrote to @a fd, equal to them in topology, values,
/// metadata and transform. Built on all threads; the file's pages are released as they are
/// copied in.
/// @throw std::runtime_error if @a fd does not hold a whole hand-over.
openvdb::GridPtrVec readHandOver(int fd);

} // namespace zeta
