#pragma once
// The snapshot files of a DEM run (docs/dem.md, "Outputs"), each written atomically (a
// temporary name renamed when complete) from a SnapshotFrame:
//  * CSV: id,x,y,vx,vy,omega of every disk (numpy.loadtxt(f, delimiter=',', skiprows=1));
//  * VTK XML unstructured grid (.vtu, ParaView): one point per disk and per wall disk (a vertex
//    cell each), point data id, velocity (3 components), spin, radius, contacts and wall
//    (0 a disk of the gas, 1 a disk of the bottom wall, 2 of the top wall), field data
//    TimeValue and the box; binary (raw appended, little- or big-endian as the machine);
//  * a ParaView data collection (.pvd) listing the .vtu files of the run in time;
//  * extended XYZ (.xyz, OVITO and ASE): Lattice (the box; under Lees-Edwards the second
//    cell vector carries the image offset), Origin, pbc, Time, and
//    Properties=id:I:1:pos:R:3:velo:R:3:spin:R:1:radius:R:1:contacts:I:1:wall:I:1.
// Numbers in the text formats are shortest round-trip decimals: the files hold the exact bits.
#include "driver/snapshot_frame.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gs::driver {

void write_snapshot_csv(const std::filesystem::path& path, const SnapshotFrame& f);
void write_snapshot_vtu(const std::filesystem::path& path, const SnapshotFrame& f);
void write_snapshot_xyz(const std::filesystem::path& path, const SnapshotFrame& f);
// entries: (time, file name relative to the .pvd's folder), in time order.
void write_snapshot_series(const std::filesystem::path& path,
                           const std::vector<std::pair<double, std::string>>& entries);

} // namespace gs::driver
