"""Chemotaxis ΔE against hand-computed values (CompuCell3D's ChemotaxisPlugin, 4.8).

Chemotaxis has no total energy whose difference ΔE would be (it depends on the source pixel,
not only on the configuration), so every case below computes the expected value by hand,
in float32 with numpy (CompuCell3D evaluates the formulas in ``float``): the kernel must give
exactly that number (``==``).  Where float32 and double differ the cases check that they do,
so a double-precision kernel would fail them.  Rules checked: which cell's data applies
(per-cell before per-type, new before old, λ = 0 per-cell data still "applies"),
ChemotactTowards (the other cell's type), DisallowChemotaxisBetweenCompartments, the
Regular and Reciprocated algorithms, several fields, the COM log-scaled formula, and the
compiled kernel against the term's Python reference on random configurations.
"""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.cells import CLUSTER
from cpm.simulation import Simulation
from steppables.facades import of

f32 = np.float32


def model(chem, dims=(14, 12, 1), fields=("F",), potts_extra=""):
    dfs = "".join(f'<DiffusionField Name="{n}"><DiffusionData><FieldName>{n}</FieldName></DiffusionData>'
                  f'</DiffusionField>' for n in fields)
    xml = f"""<CompuCell3D>
  <Potts><Dimensions x="{dims[0]}" y="{dims[1]}" z="{dims[2]}"/><Steps>1</Steps><Temperature>10</Temperature>
         {potts_extra}</Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>
    <CellType TypeName="B" TypeId="2"/></Plugin>
  <Plugin Name="Chemotaxis">{chem}</Plugin>
  <Steppable Type="DiffusionSolverFE">{dfs}</Steppable>
</CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml, None, "chem.xml"), sampler="exact")
    sim.initialize()
    return sim


def box(sim, type_name, x0, x1, y0, y1, cluster=None):
    c = sim.create_cell(sim.type_ids[type_name], cluster_id=cluster)
    sim.set_pixels(sim.lattice.box_indices(x0, x1, y0, y1, 0, 0), c)
    return c


def gradient(sim, name="F", fn=lambda x, y: 10.0 * x + y):
    v = sim.fields.view(name)
    for x in range(v.shape[0]):
        for y in range(v.shape[1]):
            v[x, y, 0] = fn(x, y)
    return v


def chem(sim, tgt_xy, src_xy, new=None):
    tgt = int(sim.lattice.index(*tgt_xy))
    src = int(sim.lattice.index(*src_xy))
    new = int(sim.lattice.field[src]) if new is None else new
    _, per = sim.delta_energy(tgt, new, src=src)
    i = [tk.name for tk in sim.term_kernels].index("Chemotaxis")
    return float(per[i])


def test_simple_formula_new_cell_then_old_cell():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3"/></ChemicalField>')
    box(sim, "A", 2, 4, 3, 7)
    gradient(sim)
    # A extends from (4,5) into Medium at (5,5): (c_src − c_tgt) λ = (45 − 55)·3
    assert chem(sim, (5, 5), (4, 5)) == -30.0
    # Medium takes (4,5) from A: Medium has no data, so A's entry applies (old-based): (55 − 45)·3
    assert chem(sim, (4, 5), (5, 5)) == 30.0
    # a type without an entry (B) does not chemotax; Medium-Medium never reaches the term
    b = box(sim, "B", 9, 10, 3, 4)
    assert chem(sim, (11, 3), (10, 3)) == 0.0
    assert chem(sim, (10, 4), (10, 5)) == 0.0
    del b


F32_CASES = {
    # attributes -> f(cs, ct, lam, s, p) in float32 (CompuCell3D's formulas)
    'SaturationCoef="2.5"': lambda cs, ct, l, s, p: l * (cs / (s + cs) - ct / (s + ct)),
    'SaturationLinearCoef="0.3"': lambda cs, ct, l, s, p: l * (cs / (s * cs + f32(1)) - ct / (s * ct + f32(1))),
    'FormulaName="SaturationDifferenceChemotaxisFormula" SaturationCoef="4"':
        lambda cs, ct, l, s, p: l * (cs - ct) / (s + cs - ct),
    'PowerCoef="3"': lambda cs, ct, l, s, p: l * f32(np.float64(cs - ct) ** np.float64(p)),
    'FormulaName="Log10DivisionFormula"': lambda cs, ct, l, s, p: l * f32(np.log10(np.float64((f32(1) + cs) /
                                                                                            (f32(1) + ct)))),
    'FormulaName="LogNatDivisionFormula"': lambda cs, ct, l, s, p: l * f32(np.log(np.float64((f32(1) + cs) /
                                                                                          (f32(1) + ct)))),
}


@pytest.mark.parametrize("attrs", sorted(F32_CASES))
def test_formulas_in_float32(attrs):
    sim = model(f'<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="7.3" {attrs}/></ChemicalField>')
    box(sim, "A", 2, 4, 3, 7)
    v = gradient(sim, fn=lambda x, y: 0.37 * x * x + 0.011 * y + 0.1)
    td = sim.terms[0].tf[0, 1]
    lam, s, p = td[0], td[1], td[2]
    cs, ct = v[4, 5, 0], v[5, 5, 0]
    expect = F32_CASES[attrs](cs, ct, lam, s, p)
    assert isinstance(expect, np.float32)
    got = chem(sim, (5, 5), (4, 5))
    assert got == float(expect)
    # in double the same formula gives another number: the test would catch a double kernel
    d = F32_CASES[attrs](np.float64(cs), np.float64(ct), np.float64(lam), np.float64(s), np.float64(p))
    if attrs.startswith("Saturation") or "Difference" in attrs:
        assert float(d) != got


def test_power_and_log_difference_limits():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="2" PowerCoef="-1"/></ChemicalField>')
    box(sim, "A", 2, 4, 3, 7)
    v = sim.fields.view("F")
    v[:] = 5.0                                        # c_s = c_t with a negative power: 9e99 λ, +inf as float
    assert chem(sim, (5, 5), (4, 5)) == np.inf
    v[5, 5, 0] = 3.0                                  # λ (c_s − c_t)^-1 = 2 / 2
    assert chem(sim, (5, 5), (4, 5)) == 1.0
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="2" '
                'FormulaName="LogNatDifferenceFormula"/></ChemicalField>')
    box(sim, "A", 2, 4, 3, 7)
    v = sim.fields.view("F")
    v[:] = 1.0                                        # c_s − c_t <= 0: −9e99 λ, −inf as float
    assert chem(sim, (5, 5), (4, 5)) == -np.inf
    v[4, 5, 0] = 1.0 + np.e
    d = v[4, 5, 0] - v[5, 5, 0]
    assert chem(sim, (5, 5), (4, 5)) == float(f32(2) * f32(np.log(np.float64(d))))


def test_two_fields_sum_in_float32():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="0.1"/></ChemicalField>'
                '<ChemicalField Name="G"><ChemotaxisByType Type="A" Lambda="0.7"/></ChemicalField>',
                fields=("F", "G"))
    box(sim, "A", 2, 4, 3, 7)
    f = gradient(sim, "F", lambda x, y: 1.1 * x)
    g = gradient(sim, "G", lambda x, y: -0.3 * x * x)
    a = (f[4, 5, 0] - f[5, 5, 0]) * f32(0.1)
    b = (g[4, 5, 0] - g[5, 5, 0]) * f32(0.7)
    assert chem(sim, (5, 5), (4, 5)) == float(f32(f32(0) + a) + b)


def test_per_cell_data_wins_even_with_zero_lambda():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3"/>'
                '<ChemotaxisByType Type="B" Lambda="5"/></ChemicalField>')
    a = box(sim, "A", 2, 4, 3, 7)
    b = box(sim, "B", 5, 7, 3, 7)
    gradient(sim)
    plugin = of(sim.terms[0])
    assert chem(sim, (5, 5), (4, 5)) == -30.0         # A's type entry (new cell first)
    cd = plugin.addChemotaxisData(a, "F")
    assert plugin.addChemotaxisData(a, "F") is cd and plugin.getChemotaxisData(a, "F") is cd
    assert plugin.getChemotaxisData(b, "F") is None and cd.getLambda() == 0.0
    # λ = 0 per-cell data applies: nothing, and neither A's type nor B's (old) entry is tried
    assert chem(sim, (5, 5), (4, 5)) == 0.0
    cd.setLambda(2.0)
    assert chem(sim, (5, 5), (4, 5)) == -20.0
    cd.setSaturationCoef(1.0)
    cs, ct = f32(45), f32(55)
    assert chem(sim, (5, 5), (4, 5)) == float(f32(2) * (cs / (f32(1) + cs) - ct / (f32(1) + ct)))
    # B into A's site: B's own type entry (new) wins over A's per-cell data (old)
    assert chem(sim, (4, 5), (5, 5)) == float((f32(55) - f32(45)) * f32(5))
    assert plugin.getFieldNamesWithChemotaxisData(a) == ["F"]
    plugin.addChemotaxisData(a, "NotAField").setLambda(100)     # kept, never read
    assert plugin.getFieldNamesWithChemotaxisData(a) == ["F", "NotAField"]
    assert chem(sim, (4, 5), (5, 5)) == 50.0


def test_chemotact_towards_and_compartments():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3" ChemotactTowards="B"/>'
                '</ChemicalField>')
    a = box(sim, "A", 2, 4, 3, 7)
    b = box(sim, "B", 5, 7, 3, 7)
    gradient(sim)
    assert chem(sim, (5, 5), (4, 5)) == -30.0         # A towards B: allowed
    assert chem(sim, (1, 5), (2, 5)) == 0.0           # A towards Medium: not listed
    # B into A's site: A's entry (old-based) checks the *new* cell's type (B): not A-towards-B? B is listed
    assert chem(sim, (4, 5), (5, 5)) == 30.0
    # per-cell: towards Medium only, and no chemotaxis between compartments
    cd = of(sim.terms[0]).addChemotaxisData(a, "F")
    cd.setLambda(1.0)
    cd.assignChemotactTowardsVectorTypes([0])
    assert cd.getChemotactTowardsVectorTypes() == [0]
    assert chem(sim, (1, 5), (2, 5)) == float(f32(20) - f32(10))
    assert chem(sim, (5, 5), (4, 5)) == -30.0         # per-cell data declines B: A's type entry (towards B)
    sim2 = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3" '
                 'DisallowChemotaxisBetweenCompartments=""/></ChemicalField>')
    a2 = box(sim2, "A", 2, 4, 3, 7, cluster=1)
    b2 = box(sim2, "A", 5, 7, 3, 7, cluster=1)
    gradient(sim2)
    assert chem(sim2, (5, 5), (4, 5)) == 0.0          # same cluster: no chemotaxis
    sim2.cells.ci[b2, CLUSTER] = 2
    assert chem(sim2, (5, 5), (4, 5)) == -30.0
    del a2


def test_per_cell_towards_falls_back_to_the_type_entry():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3"/></ChemicalField>')
    a = box(sim, "A", 2, 4, 3, 7)
    box(sim, "B", 5, 7, 3, 7)
    gradient(sim)
    cd = of(sim.terms[0]).addChemotaxisData(a, "F")
    cd.setLambda(1.0)
    cd.initializeChemotactTowardsVectorTypes("Medium")
    assert cd.okToChemotact(None, a) and not cd.okToChemotact(sim.cells.alive_ids()[1], a)
    assert chem(sim, (1, 5), (2, 5)) == 10.0          # per-cell (towards Medium): (25 − 15)·1
    assert chem(sim, (5, 5), (4, 5)) == -30.0         # per-cell declines B: A's type entry, λ 3
    with pytest.raises(ValueError, match="unknown cell type 'C'"):
        cd.initializeChemotactTowardsVectorTypes("C")
    cd.setChemotactTowards("B")                       # CompuCell3D: stores the string, changes nothing
    assert cd.chemotactTowardsTypesString == "B" and chem(sim, (1, 5), (2, 5)) == 10.0


@pytest.mark.parametrize("algorithm,expect_new,expect_medium", [("Regular", -30.0, 0.0),
                                                                   ("Reciprocated", -30.0 + 50.0, -30.0)])
def test_regular_and_reciprocated(algorithm, expect_new, expect_medium):
    sim = model(f'<Algorithm>{algorithm}</Algorithm><ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3"/>'
                '<ChemotaxisByType Type="B" Lambda="-5"/></ChemicalField>')
    box(sim, "A", 2, 4, 3, 7)
    box(sim, "B", 5, 7, 3, 7)
    gradient(sim)
    # A into B's site: Regular uses A only; Reciprocated adds B's (old) entry: (45 − 55)·(−5)
    assert chem(sim, (5, 5), (4, 5)) == expect_new
    # Medium from (1,5) into A's site (2,5): Regular does nothing for a Medium newcomer; Reciprocated
    # uses A's (old) entry: (15 − 25)·3
    assert chem(sim, (2, 5), (1, 5)) == expect_medium


def test_com_log_scaled():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="6" LogScaledCoef="0.5"/>'
                '</ChemicalField>', potts_extra="")
    box(sim, "A", 2, 5, 3, 6)                         # COM (3.5, 4.5) -> site (3, 4)
    v = gradient(sim, fn=lambda x, y: 0.5 * x + 0.25 * y)
    assert sim.terms[0].ti[0, 1, 1] == 9             # COMLogScaledChemotaxisFormula
    cs, ct, ccom = v[5, 5, 0], v[6, 5, 0], v[3, 4, 0]
    assert chem(sim, (6, 5), (5, 5)) == float((cs - ct) * f32(6) / (f32(0.5) + ccom))


def test_kernel_matches_the_python_reference_on_random_configurations():
    rs = np.random.RandomState(3)
    for alg in ("Merks", "Regular", "Reciprocated"):
        sim = model(f'<Algorithm>{alg}</Algorithm>'
                    '<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="1.7" SaturationCoef="0.8" '
                    'ChemotactTowards="Medium,B"/><ChemotaxisByType Type="B" Lambda="-2.2"/></ChemicalField>'
                    '<ChemicalField Name="G"><ChemotaxisByType Type="B" Lambda="0.9" LogScaledCoef="1.5" '
                    'DisallowChemotaxisBetweenCompartments=""/></ChemicalField>', fields=("F", "G"))
        for k in range(10):
            x0, y0 = rs.randint(0, 11), rs.randint(0, 9)
            box(sim, "AB"[k % 2], x0, x0 + 2, y0, y0 + 2, cluster=1 + k // 3)
        sim.fields.view("F")[:] = rs.uniform(0, 5, sim.fields.view("F").shape)
        sim.fields.view("G")[:] = rs.uniform(0, 5, sim.fields.view("G").shape)
        plugin = of(sim.terms[0])
        for c in sim.cells.alive_ids()[::3]:
            cd = plugin.addChemotaxisData(int(c), "G")
            cd.setLambda(rs.uniform(-2, 2))
            if c % 2:
                cd.assignChemotactTowardsVectorTypes([2])
        term = sim.terms[0]
        i = [tk.name for tk in sim.term_kernels].index("Chemotaxis")
        field = sim.lattice.field
        n = 0
        for tgt in range(sim.lattice.n_sites):
            x, y, _ = (int(v) for v in sim.lattice.coords(tgt))
            for dx, dy in ((1, 0), (0, 1), (-1, 0), (0, -1)):
                if not (0 <= x + dx < 14 and 0 <= y + dy < 12):
                    continue
                src = int(sim.lattice.index(x + dx, y + dy))
                new, old = int(field[src]), int(field[tgt])
                if new == old:
                    continue
                _, per = sim.delta_energy(tgt, new, src=src)
                assert per[i] == term.reference_delta(tgt, src, new, old), (alg, tgt, src)
                n += 1
        assert n > 100


def test_per_cell_tables_grow_with_the_cell_table():
    sim = model('<ChemicalField Name="F"><ChemotaxisByType Type="A" Lambda="3"/></ChemicalField>')
    a = box(sim, "A", 2, 4, 3, 7)
    gradient(sim)
    cd = of(sim.terms[0]).addChemotaxisData(a, "F")
    cd.setLambda(4.0)
    cap = sim.cells.capacity
    sigs = len(sim.K.evaluate.signatures)
    for _ in range(cap + 5):                          # force the cell table to reallocate
        sim.create_cell(2)
    assert sim.cells.capacity > cap and sim.terms[0].cfl.shape[0] == sim.cells.capacity
    assert cd.getLambda() == 4.0 and chem(sim, (5, 5), (4, 5)) == -40.0
    setattr(cd, "lambda", 1.5)                        # CompuCell3D's attribute (a Python keyword)
    assert getattr(cd, "lambda") == 1.5 and chem(sim, (5, 5), (4, 5)) == -15.0
    assert len(sim.K.evaluate.signatures) == sigs     # parameters are runtime arrays: no recompilation
