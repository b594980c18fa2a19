// Builds against an installed artisan: spin images of a tetrahedron; prints the
// image sum.
#include <artisan/mesh/compute_vertex_normals.h>
#include <artisan/modeldb/model_database.h>
#include <artisan/spin/compute_spin_images.h>
#include <iostream>

int main() {
    artisan::Points3 V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    artisan::Faces3 F(4, 3);
    F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
    auto op = artisan::make_oriented_points(artisan::mesh_from_arrays(V, F));
    auto s = artisan::compute_spin_images(
        op, op, {.bin_size_m = 0.25, .image_width_bins = 8});
    std::cout << "rows " << s.rows() << " schema "
              << artisan::modeldb::kSchemaVersion << "\n";
    return s.rows() == 4 && s.sum() > 0 ? 0 : 1;
}
