// Reducing butt-weld pipe tee with short pipe spools welded to each outlet
// (girth-weld beads shown as raised rings, chamfered pipe ends).
// Artisan sample model -- units: millimetres.
// Run axis = X (ends at x = +-run_len/2), branch axis = +Z.
// The tee is hollow: the run and branch bores meet inside.
// Overall size: 520 x 225.1 x 372.55 mm.

$fn = 48;

// ---- parameters ----------------------------------------------------------
run_od      = 219.1;    // 8" NPS
run_wall    = 8.18;     // schedule 40
branch_od   = 168.3;    // 6" NPS
branch_wall = 7.11;
run_len     = 520;      // end to end along X
branch_h    = 260;      // run axis to branch end
fitting_c   = 178;      // centre-to-weld distance on the run
fitting_m   = 168;      // centre-to-weld distance on the branch
bead_w      = 12;       // width of a girth-weld bead
bead_h      = 3;        // bead height above the pipe surface
bevel       = 3;        // chamfer at each open pipe end (outside)
collar_h    = 36;       // height of the forged crotch collar above the run

// crown of a weld bead: half ellipse from (r, z0) to (r, z0 + bead_w)
function bead_pts(r, z0) =
    [for (i = [0 : 8]) let(a = 180 * i / 8)
        [r + bead_h * sin(a), z0 + bead_w / 2 - bead_w / 2 * cos(a)]];

// Half cross-section (r, z) of a thick pipe from z = z_start to z = len,
// with chamfer at z = len and beads centred on every z in welds.  The inner
// radius r_in is a little smaller than the real bore, which is cut later
// (a profile touching the axis gives degenerate faces in rotate_extrude).
function pipe_profile(od, r_in, z_start, len, welds, chamfer_start) = let(r = od / 2)
    concat(
        [[r_in, z_start]],
        chamfer_start ? [[r - bevel, z_start], [r, z_start + bevel]]
                      : [[r, z_start]],
        [for (w = welds) each bead_pts(r, w - bead_w / 2)],
        [[r, len - bevel], [r - bevel, len], [r_in, len]]
    );

module run() {
    rotate([0, 90, 0])
        rotate_extrude()
            polygon(pipe_profile(run_od, run_od / 2 - run_wall - 3, -run_len / 2, run_len / 2,
                                 [-fitting_c, fitting_c], true));
}

module branch() {
    // The branch is rotated half a facet about Z so that its facets do not
    // line up with those of the collar below (surfaces of different
    // primitives with aligned, numerically almost coincident facet edges
    // leave slivers in the CSG result).
    rotate([0, 0, 180 / $fn])
        rotate_extrude()
            polygon(pipe_profile(branch_od, branch_od / 2 - branch_wall - 3, 0, branch_h, [fitting_m], false));
    // forged crotch collar where the branch leaves the run; it ends
    // slightly inside the branch wall so the surfaces cross cleanly
    cylinder(d1 = branch_od + 28, d2 = branch_od - 2, h = run_od / 2 + collar_h);
}

module bores() {
    rotate([0, 90, 0]) cylinder(d = run_od - 2 * run_wall, h = run_len + 2, center = true);
    rotate([0, 0, 180 / $fn]) cylinder(d = branch_od - 2 * branch_wall, h = branch_h + 1);
}

difference() {
    union() { run(); branch(); }
    bores();
}
