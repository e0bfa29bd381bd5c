# Genomes named in the authors' scripts (automated_sim.py, analyse_data.py) and the paper.
# A genome lists the 5x5 grid row by row from the top: 0 = no cell (N), 3 = passive (P),
# 4 = early (E), 5 = late (L).  Row i of the listing is lattice x, position j is lattice y.
# `paper`: published numbers at T = 50, K = 10 (shared/paper/PROTOCELL-MODEL.md).
# `expected_direction_deg`: the travel direction the paper's reasoning predicts (late cells lead).
genomes:
  two-cell:
    genome: "4000050000000000000000000"
    description: "two-cell morphology, one early (E) beside one late (L) cell (paper Sec. 4.1, Fig. 4)"
    script_label: twoCell
    paper: {D_um: 6.8, sigma_deg: 79.0, figure: "Fig. 4"}
  evolved-1:
    genome: "5350305554554405444054044"
    description: "evolved, trial 'first success' (paper Fig. 6)"
    script_label: trial1
    paper: {D_um_range: [21.7, 36.1], sigma_deg_range: [24.2, 30.1], figure: "Fig. 6", note: "the paper gives only the range over its three trials"}
  evolved-2:
    genome: "0333550354405444554430044"
    description: "evolved, 'second attempt' (paper Fig. 7; blueprint of the hand-crafted genome, Fig. 10)"
    script_label: trial2
    paper: {D_um_range: [21.7, 36.1], sigma_deg_range: [24.2, 30.1], figure: "Fig. 7", note: "the paper gives only the range over its three trials"}
  evolved-3:
    genome: "5355535455540454404440444"
    description: "evolved, 'third attempt' (paper Fig. 8)"
    script_label: trial3
    paper: {D_um_range: [21.7, 36.1], sigma_deg_range: [24.2, 30.1], figure: "Fig. 8", note: "the paper gives only the range over its three trials"}
  evolved-4:
    genome: "5350055444554445544455543"
    description: "evolved, 'trial 4' (in the authors' scripts; not among the paper's three figures)"
    script_label: trial4
    paper: {D_um_range: [21.7, 36.1], sigma_deg_range: [24.2, 30.1], note: "not shown in the paper; the range of the three shown trials is given for scale"}
  hand-crafted:
    genome: "4444444444544455545555555"
    description: "hand-crafted, active cells only (the authors' 'custom' genome)"
    script_label: custom
    expected_direction_deg: 0
    paper: {D_um_min: 44.0, sigma_deg_max: 15.7, note: "the paper's bound for the hand-crafted rotated variants"}
  hand-crafted-right:
    genome: "4444444444544455555555555"
    description: "hand-crafted, right-facing variant (travels towards +x; paper Fig. 11, 12)"
    script_label: custom2r
    rotation_of: hand-crafted-right
    quarter_turns: 0
    expected_direction_deg: 0
    paper: {D_um: 44.0, sigma_deg: 14.2, D_um_min: 44.0, sigma_deg_max: 15.7, figure: "Fig. 12 (5x5)"}
  hand-crafted-up:
    genome: "4455544455444554445544555"
    description: "hand-crafted, the right-facing variant turned by +90 degrees (travels towards +y)"
    script_label: custom2u
    rotation_of: hand-crafted-right
    quarter_turns: 1
    expected_direction_deg: 90
    paper: {D_um_min: 44.0, sigma_deg_max: 15.7}
  hand-crafted-left:
    genome: "5555555555544454444444444"
    description: "hand-crafted, turned by 180 degrees (travels towards -x)"
    script_label: custom2l
    rotation_of: hand-crafted-right
    quarter_turns: 2
    expected_direction_deg: 180
    paper: {D_um_min: 44.0, sigma_deg_max: 15.7}
  hand-crafted-down:
    genome: "5554455444554445544455544"
    description: "hand-crafted, turned by 270 degrees (travels towards -y)"
    script_label: custom2d
    rotation_of: hand-crafted-right
    quarter_turns: 3
    expected_direction_deg: -90
    paper: {D_um_min: 44.0, sigma_deg_max: 15.7}
  evolved-4-mirror:
    genome: "0053544455444554445534555"
    description: "evolved-4 reflected top<->bottom (lattice y -> -y: position j of each row -> 4 - j); it must travel in the mirrored direction (mean direction negated, the same D and sigma). The hand-crafted genomes are their own top-bottom mirror images (every row a palindrome), so this asymmetric genome, which travels off the mirror axis (about -90 deg), is the chirality test"
    mirror_of: evolved-4
