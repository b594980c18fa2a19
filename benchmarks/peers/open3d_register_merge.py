#!/usr/bin/python3
"""Open3D 0.16 (Debian's python3-open3d) on the task `artisan register` and
`artisan merge` do: scans of one object with no initial poses -> poses in the
first scan's frame and one merged mesh. It follows Open3D's documented recipe,
as a user would assemble it from the tutorials:

  - each scan down-sampled on a voxel grid, normals estimated, FPFH features
    ("Global registration" tutorial, its parameters as functions of the voxel);
  - every pair aligned by RANSAC on FPFH matches, then point-to-plane ICP, with
    the ICP's information matrix ("Multiway registration" tutorial: odometry
    edges between consecutive scans, loop-closure edges for the other pairs);
  - global pose-graph optimisation (Levenberg-Marquardt, edge pruning 0.25);
  - the registered full-resolution points merged and meshed by screened
    Poisson reconstruction (depth 9), the lowest-density 1 % of vertices cut
    ("Surface reconstruction" tutorial).

Usage: open3d_register_merge.py --out-poses P.json --out-mesh M.ply
           [--voxel 0.002] [--seed 1] [--poses GIVEN.json] SCAN...
With --poses the registration is skipped and the merge uses those poses (to
compare the merges alone, on the same poses).
Writes poses as `artisan register` does ({"views": [{"file", "pose"}]}, 4 x 4
row-major, view -> first view) and prints the seconds of each stage as JSON.
"""
import argparse
import json
import sys
import time

import numpy as np
import open3d as o3d


def preprocess(pcd, voxel):
    down = pcd.voxel_down_sample(voxel)
    down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    fpfh = o3d.pipelines.registration.compute_fpfh_feature(
        down, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
    return down, fpfh


def pairwise(src, dst, src_f, dst_f, voxel):
    reg = o3d.pipelines.registration
    dist = 1.5 * voxel
    ransac = reg.registration_ransac_based_on_feature_matching(
        src, dst, src_f, dst_f, True, dist,
        reg.TransformationEstimationPointToPoint(False), 3,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9),
         reg.CorrespondenceCheckerBasedOnDistance(dist)],
        reg.RANSACConvergenceCriteria(100000, 0.999))
    icp = reg.registration_icp(src, dst, 0.4 * voxel * 2.5, ransac.transformation,
                               reg.TransformationEstimationPointToPlane())
    info = reg.get_information_matrix_from_point_clouds(src, dst, 0.4 * voxel * 2.5,
                                                        icp.transformation)
    return icp.transformation, info


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scans", nargs="+")
    ap.add_argument("--out-poses", required=True)
    ap.add_argument("--out-mesh", required=True)
    ap.add_argument("--voxel", type=float, default=0.002, help="down-sampling voxel, m")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--poses", help="poses.json to merge at, instead of registering")
    a = ap.parse_args()
    o3d.utility.random.seed(a.seed)
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    t0 = time.perf_counter()
    full = [o3d.io.read_point_cloud(s) for s in a.scans]
    for s, p in zip(a.scans, full):
        if not p.has_points():
            sys.exit(f"{s}: Open3D read no points")
    if a.poses:
        with open(a.poses) as f:
            poses = [np.array(v["pose"]) for v in json.load(f)["views"]]
        if len(poses) != len(full):
            sys.exit(f"{a.poses}: {len(poses)} poses for {len(full)} scans")
    else:
        poses = register(full, a.voxel)
    t_register = time.perf_counter() - t0
    with open(a.out_poses, "w") as f:
        json.dump({"views": [{"file": s, "pose": P.tolist()} for s, P in zip(a.scans, poses)]},
                  f, indent=2)
    t0 = time.perf_counter()
    mesh = merge(full, poses, a.voxel)
    o3d.io.write_triangle_mesh(a.out_mesh, mesh)
    t_merge = time.perf_counter() - t0
    print(json.dumps({"register_s": t_register, "merge_s": t_merge,
                      "mesh_vertices": len(mesh.vertices)}))


def register(full, voxel):
    """Poses (view -> first view) by FPFH + RANSAC + ICP pairs and the pose graph."""
    reg = o3d.pipelines.registration
    feats = [preprocess(p, voxel) for p in full]
    graph = reg.PoseGraph()
    odometry = np.identity(4)
    graph.nodes.append(reg.PoseGraphNode(odometry))
    n = len(full)
    for i in range(n):
        for j in range(i + 1, n):
            # T maps scan i into scan j's frame.
            T, info = pairwise(feats[i][0], feats[j][0], feats[i][1], feats[j][1], voxel)
            if j == i + 1:
                odometry = T @ odometry
                graph.nodes.append(reg.PoseGraphNode(np.linalg.inv(odometry)))
                graph.edges.append(reg.PoseGraphEdge(i, j, T, info, uncertain=False))
            else:
                graph.edges.append(reg.PoseGraphEdge(i, j, T, info, uncertain=True))
    reg.global_optimization(
        graph, reg.GlobalOptimizationLevenbergMarquardt(),
        reg.GlobalOptimizationConvergenceCriteria(),
        reg.GlobalOptimizationOption(max_correspondence_distance=1.5 * voxel,
                                     edge_prune_threshold=0.25, reference_node=0))
    first_inv = np.linalg.inv(graph.nodes[0].pose)
    return [first_inv @ node.pose for node in graph.nodes]


def merge(full, poses, voxel):
    """The registered points meshed by screened Poisson (depth 9), the 1 % of
    vertices of lowest density cut."""
    merged = o3d.geometry.PointCloud()
    for p, P in zip(full, poses):
        q = o3d.geometry.PointCloud(p)
        q.transform(P)
        merged += q
    merged.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    merged.orient_normals_consistent_tangent_plane(10)
    mesh, density = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(merged, depth=9)
    density = np.asarray(density)
    mesh.remove_vertices_by_mask(density < np.quantile(density, 0.01))
    return mesh


if __name__ == "__main__":
    main()
