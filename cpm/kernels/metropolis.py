"""The hand-written Metropolis kernels (CompuCell3D's ``metropolisFast``, cc3d-semantics §2).

This file is a *template*: it is valid Python that is never jitted where it stands.
``compose.py`` copies its source into a generated module next to the glue it
generates for one set of declared terms, which defines:

- ``delta_energy(idx, x, y, z, src, new, old, S, TP, out)`` → ΔE summed over exactly the
  declared terms in registration order, each term's share written to ``out[i]`` (``src`` is
  the source pixel, CompuCell3D's flip neighbour: only terms declared with ``source`` read it);
- ``constraint_energy(idx, new, old, S, TP)`` → 0.0, or the non-zero value of a hard
  constraint (ConnectivityGlobal) that vetoes a copy that would otherwise be accepted;
  ``has_constraint(TP)`` says whether any is declared (a constant in a specialised
  kernel, a runtime flag in the generic one: cpm/kernels/generic.py);
- ``set_pixel(idx, new, S, TP)`` → the single write path: field, trackers that are
  compiled in, boundary set, term hooks, cell death;
- ``rng_integer(state, a, b)``, ``rng_ratio(state)`` (and ``rng_geometric_lq(state, p, log1p(-p))``) → the
  random stream chosen at generation time (CompuCell3D's MT19937 or Knuth for the
  exact sampler, xoshiro for the boundary sampler);
- the slot names of the engine state tuple ``S`` (``cpm.kernels.state``: ``S[FIELD]``,
  ``S[CI]``, ``S[PAIR_LIST]``, ...; the layout and each slot's type are listed there).

Public entry points (``sweep_exact``, ``sweep_boundary``, ``set_pixels``,
``rebuild_boundary``, ``evaluate``, ``constraint_value``) are generated wrappers around the
``_``-prefixed functions below that first replace every array by an unmanaged view
(``cpm.kernels.jit.unmanaged``).

Acceptance tuple A: (acc float64[5] = T_global, offset, k_boltzmann, acceptance fn
(0 Boltzmann, 1 FirstOrderExpansion), fluctuation fn (0 Min, 1 Max, 2 Average);
temp_by_type float64[types], < 0 where not given).
"""
# Names defined by the generated module (listed so linters and readers see them):
# delta_energy, constraint_energy, has_constraint, set_pixel, set_pixel_at, rng_integer, rng_ratio, rng_geometric_lq, log1p,
# neighbor_index, interior, offset_at, flat_at, rev_at, exp, inf, TYPE, FLUCT, has_room, set_pair (cpm.kernels.pairset), and the
# slot names of cpm.kernels.state
# (the generated header imports all of them; numba reads each as a compile-time constant).


def cell_temperature(c, ci, cf, temp_by_type, t_global):
    """A cell's fluctuation amplitude: per-cell fluctAmpl >= 0, else per type, else global."""
    f = cf[c, FLUCT]
    if f >= 0.0:
        return f
    t = temp_by_type[ci[c, TYPE]]
    if t >= 0.0:
        return t
    return t_global


def effective_temperature(new, old, ci, cf, A):
    """T of one attempt from the two cells (§2.6): Min (default), Max or ArithmeticAverage."""
    acc = A[0]
    tbt = A[1]
    tg = acc[0]
    fn = int(acc[4])
    if fn == 0:
        a = inf if new == 0 else cell_temperature(new, ci, cf, tbt, tg)
        b = inf if old == 0 else cell_temperature(old, ci, cf, tbt, tg)
        return a if a < b else b
    if fn == 1:
        a = 4.9e-324 if new == 0 else cell_temperature(new, ci, cf, tbt, tg)
        b = 4.9e-324 if old == 0 else cell_temperature(old, ci, cf, tbt, tg)
        return a if a > b else b
    if new == 0:
        return cell_temperature(old, ci, cf, tbt, tg)
    if old == 0:
        return cell_temperature(new, ci, cf, tbt, tg)
    return 0.5 * (cell_temperature(new, ci, cf, tbt, tg) + cell_temperature(old, ci, cf, tbt, tg))


def acceptance(dE, T, A):
    """CompuCell3D's acceptance probability (§2.5)."""
    acc = A[0]
    if T <= 0.0:
        if dE > 0.0:
            return 0.0
        if dE == 0.0:
            return 0.5
        return 1.0
    offset = acc[1]
    if dE <= offset:
        return 1.0
    if acc[3] == 1.0:
        p = 1.0 - (dE - offset) / (acc[2] * T)
        return p if p > 0.0 else 0.0
    return exp(-(dE - offset) / (acc[2] * T))


def copy_target(x, y, z, k, S):
    """(flat index, x, y, z) of the k-th copy neighbour of (x, y, z); index -1 outside a NoFlux axis."""
    dims = S[DIMS]
    dx, dy, dz = offset_at(S[COPY_OFF], k, y, z)     # square or hexagonal table (cpm.site_offsets)
    tx = x + dx
    ty = y + dy
    tz = z + dz
    nx = dims[0]
    ny = dims[1]
    per = S[PERIODIC]
    nz = dims[2]
    if tx < 0 or tx >= nx:
        if per[0] == 0:
            return -1, tx, ty, tz
        tx = tx % nx
    if ty < 0 or ty >= ny:
        if per[1] == 0:
            return -1, tx, ty, tz
        ty = ty % ny
    if tz < 0 or tz >= nz:
        if per[2] == 0:
            return -1, tx, ty, tz
        tz = tz % nz
    return tx + nx * (ty + ny * tz), tx, ty, tz


def evaluate_at(tgt, x, y, z, src, new, old, S, TP, A, out):
    """ΔE, T and P of copying ``new`` (from site ``src``) onto ``tgt`` = (x, y, z) (currently ``old``)."""
    dE = delta_energy(tgt, x, y, z, src, new, old, S, TP, out)
    T = effective_temperature(new, old, S[CI], S[CF], A)
    return dE, T, acceptance(dE, T, A)


def _evaluate(tgt, src, new, old, S, TP, A, out):
    """``evaluate_at`` for a flat index (Python callers: replay, tests)."""
    dims = S[DIMS]
    nx = dims[0]
    ny = dims[1]
    return evaluate_at(tgt, tgt % nx, (tgt // nx) % ny, tgt // (nx * ny), src, new, old, S, TP, A, out)


def _sweep_exact(n_attempts, start, S, TP, A, rng, out, trace, stats):
    """Attempts ``start .. n_attempts-1`` of one MCS with CompuCell3D's draw order (§2.3).

    Draws per attempt: x, y, z (z even when nz == 1), the neighbour index unless the
    source is frozen, and the acceptance ratio only when P < 1.  When ``trace`` has
    rows, one row per energy-evaluated attempt is written (target xyz, source xyz, T,
    accepted, P, per-term ΔE); the function returns early when the buffer is full so
    the caller can flush it and resume at the returned attempt number.
    stats: int64[4] += (accepted, energy evaluations, trace rows written, 0).
    """
    field = S[FIELD]
    dims = S[DIMS]
    ci = S[CI]
    frozen = S[FROZEN]
    nk = S[COPY_OFF].shape[0]
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    cap = trace.shape[0]
    nterm = out.shape[0]
    rows = 0
    for a in range(start, n_attempts):
        if cap > 0 and rows == cap:
            stats[2] += rows
            return a
        x = rng_integer(rng, 0, nx - 1)
        y = rng_integer(rng, 0, ny - 1)
        z = rng_integer(rng, 0, nz - 1)
        src = x + nx * (y + ny * z)
        new = field[src]
        if new != 0 and frozen[ci[new, TYPE]] != 0:
            continue
        k = rng_integer(rng, 0, nk - 1)
        tgt, tx, ty, tz = copy_target(x, y, z, k, S)
        if tgt < 0:
            continue
        old = field[tgt]
        if old == new:
            continue
        if old != 0 and frozen[ci[old, TYPE]] != 0:
            continue
        dE, T, P = evaluate_at(tgt, tx, ty, tz, src, new, old, S, TP, A, out)
        stats[1] += 1
        ok = P >= 1.0
        if not ok:
            ok = rng_ratio(rng) < P
        ce = 0.0
        if has_constraint(TP) and (ok or cap > 0):
            ce = constraint_energy(tgt, new, old, S, TP)
            if ce != 0.0:
                ok = False
        if cap > 0:
            r = trace[rows]
            r[0] = tx
            r[1] = ty
            r[2] = tz
            r[3] = x
            r[4] = y
            r[5] = z
            r[6] = T
            r[7] = 1.0 if ok else 0.0
            r[8] = P
            for i in range(nterm):
                r[9 + i] = out[i]
            r[9 + nterm] = ce
            rows += 1
        if ok:
            set_pixel_at(tgt, tx, ty, tz, new, S, TP)
            stats[0] += 1
    stats[2] += rows
    return n_attempts


def _sweep_boundary(n_attempts, S, TP, A, rng, out, stats):
    """One MCS of ``n_attempts`` attempts, simulating only those that can change anything.

    An attempt is a uniform (source site, neighbour index k) pair among N·nk.  It can
    copy only when the pair is *active*: source and target in different cells, neither
    frozen, target on the lattice.  The sampler keeps the set E of active pairs, so the
    number of no-op attempts before the next active one is geometric with
    p = |E| / (N·nk), and that pair is uniform over E.  Memorylessness lets p be
    recomputed after every copy.  Same Markov chain in distribution as ``sweep_exact``.
    stats: int64[4] += (accepted, energy evaluations, 0, active attempts).
    Returns -1 when the MCS is done, or the attempts still to do when the pair set
    (cpm/kernels/pairset.py) has no room for one more write: the caller grows it and calls
    again with that number, which continues the same chain (the pause comes before any draw).
    """
    field = S[FIELD]
    nk = S[COPY_OFF].shape[0]
    blist = S[PAIR_LIST]
    bsize = S[PAIR_COUNT]
    rows = S[PAIR_POS]
    n_pairs = field.shape[0] * nk
    nx = S[DIMS][0]
    ny = S[DIMS][1]
    nxy = nx * ny
    remaining = n_attempts
    last_nb = -1
    p = 0.0
    lq = 0.0
    while True:
        if not has_room(blist, rows, bsize, nk):
            return remaining
        nb = bsize[0]
        if nb == 0:
            break
        if nb != last_nb:          # |E| changes only on accepted copies: log1p(-p) once per change
            last_nb = nb
            p = nb / n_pairs
            lq = log1p(-p) if p < 1.0 else 0.0
        g = rng_geometric_lq(rng, p, lq)
        if g >= remaining:
            break
        remaining -= g + 1
        e = blist[rng_integer(rng, 0, nb - 1)]
        src = e // nk
        k = e - src * nk
        stats[3] += 1
        new = field[src]
        x = src % nx
        y = (src // nx) % ny
        z = src // nxy
        tgt, tx, ty, tz = copy_target(x, y, z, k, S)
        old = field[tgt]
        dE, T, P = evaluate_at(tgt, tx, ty, tz, src, new, old, S, TP, A, out)
        stats[1] += 1
        ok = P >= 1.0
        if not ok:
            ok = rng_ratio(rng) < P
        if has_constraint(TP) and ok:
            ok = constraint_energy(tgt, new, old, S, TP) == 0.0
        if ok:
            set_pixel_at(tgt, tx, ty, tz, new, S, TP)
            stats[0] += 1
    return -1


def _sweeps_exact(n_mcs, mcs0, hooks, start, n_attempts, S, TP, A, rng, out, trace, stats):
    """``n_mcs`` consecutive MCS of the exact sampler in one call, the first from attempt
    ``start``; ``hooks``: the terms' per-MCS hooks before each MCS (``mcs0``, ``mcs0 + 1``, ...:
    the run loop between steppable calls), else none (one MCS from Python, a traced MCS).  The
    same draws and copies as one call per MCS.  Returns ``n_attempts``, or the attempt to resume
    at when the trace buffer filled (tracing callers pass ``n_mcs = 1``)."""
    a = start
    for m in range(n_mcs):
        if hooks:
            mcs_hooks(mcs0 + m, S, TP)
        a = _sweep_exact(n_attempts, a, S, TP, A, rng, out, trace, stats)
        if a < n_attempts:
            return a
        a = int64(0)
    return n_attempts


def _sweeps_boundary(n_mcs, mcs0, hooks, n_attempts, S, TP, A, rng, out, stats):
    """``n_mcs`` consecutive MCS of the boundary sampler in one call (see ``_sweeps_exact``;
    ``hooks`` as there).  Returns how many MCS were completed: fewer than ``n_mcs`` when the
    pair set needed room, the attempts left of the MCS in progress then kept in PAIR_COUNT[4]
    (the next call resumes it without running its MCS hooks again)."""
    cnt = S[PAIR_COUNT]
    for m in range(n_mcs):
        left = cnt[4]
        if left < 0:
            if hooks:
                mcs_hooks(mcs0 + m, S, TP)
            left = n_attempts
        cnt[4] = -1
        left = _sweep_boundary(left, S, TP, A, rng, out, stats)
        if left >= 0:
            cnt[4] = left
            return m
    return n_mcs


def _set_pixels(indices, new, S, TP):
    """Python-side writes (initializers, steppables): the same write path as the sampler.
    Returns how many were written: fewer than all when the pair set needs room (grow, then
    write the rest)."""
    nk = S[COPY_OFF].shape[0]
    for i in range(indices.shape[0]):
        if not has_room(S[PAIR_LIST], S[PAIR_POS], S[PAIR_COUNT], nk):
            return i
        set_pixel(indices[i], new, S, TP)
    return indices.shape[0]


def pair_active(src, tgt, S):
    """A copy attempt src → tgt can change the lattice: different cells, neither frozen."""
    field = S[FIELD]
    ci = S[CI]
    frozen = S[FROZEN]
    a = field[src]
    b = field[tgt]
    if a == b:
        return False
    if a != 0 and frozen[ci[a, TYPE]] != 0:
        return False
    if b != 0 and frozen[ci[b, TYPE]] != 0:
        return False
    return True


def _rebuild_boundary(S):
    """Recompute the active-pair set from scratch (after loading a state or changing types),
    in the order of the sites and offsets.  Returns (active pairs, boundary sites) of the
    lattice; the set is rebuilt only when they fit its arrays (else: grow and call again)."""
    field = S[FIELD]
    off = S[COPY_OFF]
    dims = S[DIMS]
    per = S[PERIODIC]
    rows = S[PAIR_POS]
    blist = S[PAIR_LIST]
    site_row = S[PAIR_ROW_OF]
    cnt = S[PAIR_COUNT]
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    nk = off.shape[0]
    for fill in range(2):
        nb = 0
        nsites = 0
        for idx in range(field.shape[0]):
            x = idx % nx
            y = (idx // nx) % ny
            z = idx // (nx * ny)
            here = 0
            for k in range(nk):
                dx, dy, dz = offset_at(off, k, y, z)
                q = neighbor_index(x, y, z, dx, dy, dz, nx, ny, nz, per[0], per[1], per[2])
                if q >= 0 and pair_active(idx, q, S):
                    if fill == 1:
                        set_pair(idx, k, nk, True, blist, rows, site_row, cnt)
                    here += 1
            nb += here
            if here > 0:
                nsites += 1
        if fill == 1 or nb > blist.shape[0] or (cnt[5] == 0 and nsites > rows.shape[0]):
            return nb, nsites
        if cnt[5] != 0:            # dense: every site keeps its row, emptied
            for r in range(rows.shape[0]):
                for j in range(nk):
                    rows[r, j] = -1
                rows[r, nk + 1] = 0
        else:
            for h in range(site_row.shape[0]):
                site_row[h] = -1
            cnt[1] = 0
            cnt[2] = -1
            cnt[3] = 0
        cnt[0] = 0
        cnt[4] = -1
    return nb, nsites


def boundary_update(idx, x, y, z, S):
    """Active pairs after site idx changed: its own nk pairs and the reverse pair of each neighbour."""
    off = S[COPY_OFF]
    dims = S[DIMS]
    per = S[PERIODIC]
    rev = S[REV_K]
    nk = off.shape[0]
    flat = S[COPY_FLAT]
    inner = interior(x, y, z, S[COPY_MARGIN], dims)
    for k in range(nk):
        if inner:
            q = idx + flat_at(flat, k, y, z)
        else:
            dx, dy, dz = offset_at(off, k, y, z)
            q = neighbor_index(x, y, z, dx, dy, dz, dims[0], dims[1], dims[2], per[0], per[1], per[2])
            if q < 0:
                continue
        pair_membership(idx, k, pair_active(idx, q, S), S)
        pair_membership(q, rev_at(rev, k, y, z), pair_active(q, idx, S), S)


def pair_membership(site, k, active, S):
    """O(1) insert of (site, k) into / removal from the active-pair set (cpm/kernels/pairset.py)."""
    set_pair(site, k, S[COPY_OFF].shape[0], active, S[PAIR_LIST], S[PAIR_POS], S[PAIR_ROW_OF], S[PAIR_COUNT])
