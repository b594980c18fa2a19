// 90-degree long-radius pipe elbow with a flange on each end.
// Artisan sample model -- units: millimetres.
// The bend lies in the XY plane around the Z axis: leg 1 ends on the -Y
// side (flange face at y = -tangent, pipe axis x = bend_r), leg 2 on the
// -X side (flange face at x = -tangent, pipe axis y = bend_r).
// The pipe is hollow (schedule 40 bore).
// Overall size: 306.35 x 306.35 x 227.9 mm (the flange discs are 40-gons turned half a facet).

$fn = 40;

// ---- parameters ----------------------------------------------------------
pipe_od     = 114.3;    // 4" NPS
pipe_id     = 102.3;    // schedule 40
bend_r      = 152.4;    // centre-line bend radius (1.5 D, "long radius")
tangent     = 40;       // straight leg between bend and flange face
bend_steps  = 12;       // segments along the 90-degree arc
flange_od   = 228.6;
flange_t    = 24;
hub_d       = 135;      // tapered hub behind the flange disc
hub_len     = 18;
bolt_n      = 8;
bolt_pcd    = 190.5;
bolt_hole_d = 19;

// ---- swept tube ----------------------------------------------------------
// The tube (bend + both legs) is ONE polyhedron whose cross-section rings
// are all computed by ring(), so the joints between the straight legs and
// the arc have no near-coincident vertices (CSG of separately generated
// cylinders and a rotate_extrude leaves slivers there).
function ring(c, u, r, n) =
    [for (i = [0 : n - 1]) let(a = 360 * i / n)
        c + r * cos(a) * u + r * sin(a) * [0, 0, 1]];

// ring centres and in-plane radial direction u (the other axis is +Z)
function path(ext) = concat(
    [[[bend_r, -tangent - ext, 0], [1, 0, 0]]],                    // leg 1 start
    [for (k = [0 : bend_steps]) let(p = 90 * k / bend_steps)
        [[bend_r * cos(p), bend_r * sin(p), 0], [cos(p), sin(p), 0]]], // arc
    [[[-tangent - ext, bend_r, 0], [0, 1, 0]]]                     // leg 2 end
);

module tube(d, ext) {
    n = $fn;
    P = path(ext);
    m = len(P);
    pts = [for (j = [0 : m - 1]) each ring(P[j][0], P[j][1], d / 2, n)];
    side = [for (j = [0 : m - 2], i = [0 : n - 1]) each [
        [j * n + i, j * n + (i + 1) % n, (j + 1) * n + i],
        [(j + 1) * n + i, j * n + (i + 1) % n, (j + 1) * n + (i + 1) % n]]];
    caps = [[for (i = [n - 1 : -1 : 0]) i],
            [for (i = [0 : n - 1]) (m - 1) * n + i]];
    polyhedron(points = pts, faces = concat(side, caps), convexity = 4);
}

// ---- flange on a leg -----------------------------------------------------
// flange disc + hub along local +Z, flange face at z = 0
module flange() {
    difference() {
        // rotated by half a facet so that no facet edge of the flange is
        // (numerically almost) aligned with a facet edge of the tube
        rotate([0, 0, 180 / $fn]) union() {
            cylinder(d = flange_od, h = flange_t);
            // hub tapers to just below the pipe OD so that its surface cuts
            // the tube at a clean (non-tangent) intersection
            cylinder(d1 = hub_d, d2 = pipe_od - 4, h = flange_t + hub_len);
        }
        for (i = [0 : bolt_n - 1])
            rotate([0, 0, 360 / bolt_n * (i + 0.5)])
                translate([bolt_pcd / 2, 0, -1])
                    cylinder(d = bolt_hole_d, h = flange_t + 2, $fn = 20);
    }
}

difference() {
    union() {
        tube(pipe_od, -1);   // starts 1 mm inside each flange disc
        translate([bend_r, -tangent, 0]) rotate([-90, 0, 0]) flange();
        translate([-tangent, bend_r, 0]) rotate([0, 90, 0]) flange();
    }
    tube(pipe_id, 1);        // bore sticks 1 mm out of each flange face
}
