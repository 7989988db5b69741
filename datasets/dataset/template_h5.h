// A head template stored inside an HDF5 file (prepared datasets, checkpoints, caches): the group layout is
//   <group>/positions (V,3) float32 cm   <group>/faces (F,3) int32   <group>/uvs (T,2) float32
//   <group>/face_uvs (F,3) int32          <group>/vertex_part (V) int32, attribute `names` = part_names()
//   <group>/masks (5,R,R) uint8, attribute `names` = mask_names()
//   <group>/landmarks (L) int32, attribute `names` = the landmark names
//   <group>/identity_basis (K,V,3) float32 (only when the template has one)
//   attributes on <group>: name, hash (template_hash), attribution
#pragma once
#include <string>

#include "datasets/template/head_template.h"
#include "framework/io/hdf5/h5file.h"

namespace hf::data {

void write_template_h5(io::H5File& file, const std::string& group, const HeadTemplate& t);
// Reads and validates it; a stored hash that differs from the recomputed one is an error naming the file.
HeadTemplate read_template_h5(const io::H5File& file, const std::string& group);

}  // namespace hf::data
