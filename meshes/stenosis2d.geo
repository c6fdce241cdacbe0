// Stenosed artery of the seed paper (shared/paper-case.md), 2D, SI units (m).
//
// Lumen x in [0, L], y in [0, D]; walls of thickness h below and above; a plaque on the
// lower wall (part of the solid) with a cosine rise to its crest at xc and a straight,
// steep downstream face of length lsd down to its foot (plaque_shape = 1), or the
// symmetric cosine (plaque_shape = 0).  Every value can be changed without editing this
// file: stenofsi -mesh_set name:value,..., or gmsh -setnumber name value.
//
// Physical names: surfaces "fluid", "solid"; curves "inlet", "outlet", "interface"
// (lumen boundary on both walls, plaque included), "wall_fixed" (outer wall boundaries and
// wall ends).  regions = 1 builds the lumen alone with rigid walls named "wall";
// regions = 2 builds the walls alone.
If (!Exists(L)) L = 0.06; EndIf              // artery length (m)
If (!Exists(D)) D = 0.006; EndIf             // lumen height (m)
If (!Exists(h)) h = 0.001; EndIf             // wall thickness (m)
If (!Exists(severity)) severity = 0.5; EndIf // plaque height / D (-)
If (!Exists(xc)) xc = 0.015; EndIf           // plaque crest position (m)
If (!Exists(ls)) ls = 0.01; EndIf            // length of the full cosine plaque (m)
If (!Exists(lsd)) lsd = 0.001; EndIf         // length of the steep downstream face (m)
If (!Exists(plaque_shape)) plaque_shape = 1; EndIf // 1: steep downstream face, 0: symmetric cosine
If (!Exists(lc)) lc = 5e-4; EndIf            // mesh size away from the plaque (m)
If (!Exists(lc_fine)) lc_fine = 2.5e-4; EndIf // mesh size along the lower lumen boundary near the plaque (m)
If (!Exists(fine_before)) fine_before = 0.002; EndIf // refined stretch starts this far upstream of the plaque (m)
If (!Exists(fine_after)) fine_after = 0.014; EndIf   // ... and ends this far downstream of its foot (m)
If (!Exists(fine_width)) fine_width = 0.0015; EndIf  // distance over which the size grows back to lc (m)
If (!Exists(lc_foot)) lc_foot = 1.25e-4; EndIf // mesh size at the plaque's downstream foot (m)
If (!Exists(foot_radius)) foot_radius = 0.001; EndIf // radius of the refinement at the foot (m)
If (!Exists(npl)) npl = 24; EndIf            // spline points on each cosine side (-)
If (!Exists(regions)) regions = 0; EndIf     // 0: fluid and solid, 1: fluid only, 2: solid only

delta = severity * D;
xa = xc - ls / 2;                            // upstream foot
xb = (plaque_shape == 1) ? xc + lsd : xc + ls / 2; // downstream foot
xf0 = xa - fine_before;
xf1 = xb + fine_after;
If (xf0 <= 0 || xf1 >= L || xa <= 0)
  Error("stenosis2d.geo: the plaque and its refined stretch must lie inside (0, L)");
  Abort;
EndIf

// ---- lower lumen boundary, left to right
p0 = newp; Point(p0) = {0, 0, 0, lc};
pf0 = newp; Point(pf0) = {xf0, 0, 0, lc};
pa = newp; Point(pa) = {xa, 0, 0, lc};
rise[] = {pa};
For i In {1 : npl - 1}
  x = xa + (xc - xa) * i / npl;
  q = newp; Point(q) = {x, delta / 2 * (1 + Cos(2 * Pi * (x - xc) / ls)), 0, lc};
  rise[] += {q};
EndFor
pc = newp; Point(pc) = {xc, delta, 0, lc};
rise[] += {pc};
If (plaque_shape == 0)
  fall[] = {pc};
  For i In {1 : npl - 1}
    x = xc + (xb - xc) * i / npl;
    q = newp; Point(q) = {x, delta / 2 * (1 + Cos(2 * Pi * (x - xc) / ls)), 0, lc};
    fall[] += {q};
  EndFor
EndIf
pb = newp; Point(pb) = {xb, 0, 0, lc};
pf1 = newp; Point(pf1) = {xf1, 0, 0, lc};
pL = newp; Point(pL) = {L, 0, 0, lc};
pLD = newp; Point(pLD) = {L, D, 0, lc};
p0D = newp; Point(p0D) = {0, D, 0, lc};

c1 = newl; Line(c1) = {p0, pf0};
c2 = newl; Line(c2) = {pf0, pa};
c3 = newl; Spline(c3) = rise[];
c4 = newl;
If (plaque_shape == 1)
  Line(c4) = {pc, pb};
Else
  fall[] += {pb};
  Spline(c4) = fall[];
EndIf
c5 = newl; Line(c5) = {pb, pf1};
c6 = newl; Line(c6) = {pf1, pL};
lower[] = {c1, c2, c3, c4, c5, c6};
cout = newl; Line(cout) = {pL, pLD};
cup = newl; Line(cup) = {pLD, p0D};    // upper lumen boundary, right to left
cin = newl; Line(cin) = {p0, p0D};     // inlet, bottom to top

// ---- walls
pbl = newp; Point(pbl) = {0, -h, 0, lc};
pbr = newp; Point(pbr) = {L, -h, 0, lc};
ptl = newp; Point(ptl) = {0, D + h, 0, lc};
ptr = newp; Point(ptr) = {L, D + h, 0, lc};
cbot = newl; Line(cbot) = {pbl, pbr};
cbr = newl; Line(cbr) = {pbr, pL};
cbl = newl; Line(cbl) = {p0, pbl};
ctop = newl; Line(ctop) = {ptr, ptl};
ctr = newl; Line(ctr) = {pLD, ptr};
ctl = newl; Line(ctl) = {ptl, p0D};

If (regions != 2)
  lf = newll; Curve Loop(lf) = {c1, c2, c3, c4, c5, c6, cout, cup, -cin};
  sf = news; Plane Surface(sf) = {lf};
  Physical Surface("fluid") = {sf};
  Physical Curve("inlet") = {cin};
  Physical Curve("outlet") = {cout};
EndIf
If (regions != 1)
  lb = newll; Curve Loop(lb) = {cbot, cbr, -c6, -c5, -c4, -c3, -c2, -c1, cbl};
  sb = news; Plane Surface(sb) = {lb};
  lt = newll; Curve Loop(lt) = {-cup, ctr, ctop, ctl};
  st = news; Plane Surface(st) = {lt};
  Physical Surface("solid") = {sb, st};
  Physical Curve("wall_fixed") = {cbot, cbr, cbl, ctop, ctr, ctl};
EndIf
If (regions == 1)
  Physical Curve("wall") = {lower[], cup};
Else
  Physical Curve("interface") = {lower[], cup};
EndIf

// ---- mesh size: fine along the plaque and downstream of it, finest at the foot
Field[1] = Distance;
Field[1].CurvesList = {c2, c3, c4, c5};
Field[1].NumPointsPerCurve = 400;
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = lc_fine;
Field[2].SizeMax = lc;
Field[2].DistMin = 0;
Field[2].DistMax = fine_width;
Field[3] = Distance;
Field[3].PointsList = {pb};
Field[4] = Threshold;
Field[4].InField = 3;
Field[4].SizeMin = lc_foot;
Field[4].SizeMax = lc;
Field[4].DistMin = foot_radius / 4;
Field[4].DistMax = foot_radius;
Field[5] = Min;
Field[5].FieldsList = {2, 4};
Background Field = 5;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeMax = lc;
Mesh.ElementOrder = 2;
Mesh.SecondOrderLinear = 0; // mid-edge nodes on the curved plaque lie on the curve
