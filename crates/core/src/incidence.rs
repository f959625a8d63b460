//! Which triangles touch each vertex, for walks over a mesh's neighbourhoods.

/// Which triangles touch each vertex (compressed rows).
pub(crate) struct Incidence {
    offsets: Vec<u32>,
    triangles: Vec<u32>,
}

impl Incidence {
    pub(crate) fn new(triangles: &[[u32; 3]], vertex_count: usize) -> Self {
        let mut offsets = vec![0u32; vertex_count + 1];
        for &v in triangles.iter().flatten() {
            offsets[v as usize + 1] += 1;
        }
        for i in 0..vertex_count {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut incident = vec![0u32; offsets[vertex_count] as usize];
        for (t, triangle) in triangles.iter().enumerate() {
            for &v in triangle {
                incident[fill[v as usize] as usize] = t as u32;
                fill[v as usize] += 1;
            }
        }
        Self {
            offsets,
            triangles: incident,
        }
    }

    pub(crate) fn vertex_count(&self) -> usize {
        self.offsets.len() - 1
    }

    pub(crate) fn triangles_of(&self, v: u32) -> &[u32] {
        &self.triangles[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }

    /// Hands all vertices to `take` in runs of `run_len` (the last one shorter), each grown
    /// breadth-first from a vertex left on the frontier of the run before (or the first vertex
    /// not yet placed), in the order the growth reaches them; stops early if `take` says so.
    pub(crate) fn breadth_first_runs(
        &self,
        triangles: &[[u32; 3]],
        run_len: usize,
        mut take: impl FnMut(Vec<u32>) -> bool,
    ) {
        const PLACED: u32 = u32::MAX;
        let vertex_count = self.vertex_count();
        // Per vertex: the last run that queued it, or PLACED.
        let mut state = vec![PLACED - 1; vertex_count];
        let mut queue = Vec::new();
        let (mut placed, mut next_unplaced, mut seed) = (0, 0, None);
        for run in 0.. {
            if placed == vertex_count {
                break;
            }
            queue.clear();
            queue.extend(seed);
            let mut head = 0;
            let mut owned = Vec::with_capacity(run_len);
            while owned.len() < run_len && placed < vertex_count {
                if head == queue.len() {
                    while state[next_unplaced] == PLACED {
                        next_unplaced += 1;
                    }
                    queue.push(next_unplaced as u32);
                }
                let v = queue[head];
                head += 1;
                state[v as usize] = PLACED;
                placed += 1;
                owned.push(v);
                for &t in self.triangles_of(v) {
                    for u in triangles[t as usize] {
                        let s = &mut state[u as usize];
                        if *s != run && *s != PLACED {
                            *s = run;
                            queue.push(u);
                        }
                    }
                }
            }
            // Queued in this run but not placed: next to the run, so the next one grows from there.
            seed = queue.get(head).copied();
            if !take(owned) {
                break;
            }
        }
    }
}
