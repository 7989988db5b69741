// A tiny hand-made "head" for the mesh-VAE tests: an nx x ny grid (z = 0, cm) split into the 8 parts (4 columns x 2
// rows of blocks), a valid HeadTemplate of it (UVs = grid coordinates, empty masks), and its COMA-style hierarchy
// built by grid sub-sampling (keep the even rows and columns), so the model tests need no decimator.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "datasets/template/head_template.h"
#include "framework/io/hdf5/h5file.h"
#include "models/mesh_vae/hierarchy/mesh_hierarchy.h"

namespace hf::test {

// The scaled Laplacian -D^-1/2 A D^-1/2 of the faces' edge graph (the formula of spec §2.1).
SparseMatrixPtr grid_laplacian(int64_t num_vertices, const std::vector<std::array<int32_t, 3>>& faces);
// A grid's hierarchy with `levels` halvings per side: down = selection of the even (i, j), up = the average of the
// nearest kept neighbours (rows sum to 1, kept vertices reproduce themselves).
mesh_vae::MeshHierarchy grid_hierarchy(int64_t nx, int64_t ny, int64_t levels);
// The grid template: vertex (i, j) = index j * nx + i at (i, j, 0); part = 4 column blocks x 2 row blocks.
data::HeadTemplate grid_template(int64_t nx, int64_t ny);
// The full hierarchy and the 8 parts' (each part block is itself a grid); factors left empty (no decimator ran).
mesh_vae::TemplateHierarchy grid_template_hierarchy(int64_t nx, int64_t ny, int64_t levels);

// S subjects on the grid template: each moves every part by its own smooth bump (random amplitude per subject and
// part) plus class shifts of the labels `gender` (female/male) and `age` (young/old), in cm.
Tensor grid_subjects(const data::HeadTemplate& t, int64_t S, uint64_t seed, std::vector<int64_t>* gender = nullptr,
                     std::vector<int64_t>* age = nullptr);
// A prepared-dataset HDF5 file (the geometry part of issue 5's layout: /vertices, /ids, /split, /labels/<name> with
// `classes`, /template) of grid_subjects; every `test_every`-th subject is in the test split (0: none).
// `extra` writes more datasets into the same file (the texture tests' maps), given the subjects' labels.
using GridExtra = std::function<void(io::H5File&, const std::vector<int64_t>& gender, const std::vector<int64_t>& age)>;
void write_grid_dataset(const std::filesystem::path& file, int64_t nx, int64_t ny, int64_t S, uint64_t seed,
                        int64_t test_every = 5, const GridExtra& extra = {});

}  // namespace hf::test
