//! The FMI 3 view of the variable table: consecutive scalar variables that share a name up
//! to their last index (`p_f[1]` … `p_f[14]`, `marker[1].rotation[1,1]` … `[3,3]`,
//! `der(z[1])` … `der(z[6])`) become one array variable with `Dimension`s, as FMI 3.0 allows
//! for vectors and matrices. Its value reference is that of its first element in the FMI 2
//! table, so each array element maps back to one scalar of [`Model`](super::core::Model);
//! the independent variable `time`, which FMI 3 requires, gets the next free reference.

use super::core::Variable;

/// One FMI 3 variable over the scalar table: elements `first .. first + len` (row-major).
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayVariable {
    /// The name without the element index (`p_f`, `marker[1].rotation`, `der(z)`).
    pub name: String,
    /// Its FMI 3 value reference: the scalar value reference of its first element.
    pub value_reference: u32,
    /// Scalar value reference of the first element.
    pub first: u32,
    /// Number of elements.
    pub len: usize,
    /// Dimensions (empty for a scalar).
    pub dims: Vec<usize>,
}

/// What an FMI 3 value reference stands for, element by element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    /// The independent variable.
    Time,
    /// A scalar of the model's table.
    Scalar(u32),
}

/// The array variables of a model's table, in table order.
#[derive(Clone, Debug)]
pub struct Arrays {
    pub variables: Vec<ArrayVariable>,
    /// Value reference of `time`.
    pub time_value_reference: u32,
    /// For each scalar value reference, the index of the array variable holding it.
    of_scalar: Vec<usize>,
}

/// Split `name` into its base and its element index (1-based, one entry per dimension).
fn split(name: &str) -> (String, Option<Vec<usize>>) {
    if let Some(inner) = name.strip_prefix("der(").and_then(|s| s.strip_suffix(')')) {
        let (base, idx) = split(inner);
        return (format!("der({base})"), idx);
    }
    if let Some(head) = name.strip_suffix(']') {
        if let Some(open) = head.rfind('[') {
            let idx: Option<Vec<usize>> = head[open + 1..].split(',').map(|s| s.trim().parse().ok()).collect();
            if let Some(idx) = idx.filter(|i| !i.is_empty() && i.iter().all(|&k| k >= 1)) {
                return (head[..open].to_string(), Some(idx));
            }
        }
    }
    (name.to_string(), None)
}

/// The row-major index tuples of an array with dimensions `dims`.
fn row_major(dims: &[usize]) -> Vec<Vec<usize>> {
    let mut all = vec![Vec::new()];
    for &d in dims {
        all = all.into_iter().flat_map(|p: Vec<usize>| (1..=d).map(move |k| [p.clone(), vec![k]].concat())).collect();
    }
    all
}

impl Arrays {
    /// Group the scalar table `vars` (value reference = position) into array variables. A
    /// run of indexed names becomes an array only when its indices are exactly the row-major
    /// enumeration of its dimensions; anything else stays scalar.
    pub fn of(vars: &[Variable]) -> Arrays {
        let split: Vec<(String, Option<Vec<usize>>)> = vars.iter().map(|v| split(&v.name)).collect();
        let mut variables = Vec::new();
        let mut of_scalar = vec![0; vars.len()];
        let mut i = 0;
        while i < vars.len() {
            let (base, idx) = &split[i];
            let mut run = 1;
            if let Some(first) = idx {
                while i + run < vars.len()
                    && split[i + run].0 == *base
                    && split[i + run].1.as_ref().is_some_and(|k| k.len() == first.len())
                {
                    run += 1;
                }
                let idx_of_run: Vec<Vec<usize>> = split[i..i + run].iter().filter_map(|(_, k)| k.clone()).collect();
                let dims: Vec<usize> =
                    (0..first.len()).map(|d| idx_of_run.iter().map(|k| k[d]).max().unwrap_or(1)).collect();
                if row_major(&dims) == idx_of_run {
                    for s in &mut of_scalar[i..i + run] {
                        *s = variables.len();
                    }
                    variables.push(ArrayVariable {
                        name: base.clone(),
                        value_reference: i as u32,
                        first: i as u32,
                        len: run,
                        dims,
                    });
                    i += run;
                    continue;
                }
                run = 1;
            }
            of_scalar[i] = variables.len();
            variables.push(ArrayVariable {
                name: vars[i].name.clone(),
                value_reference: i as u32,
                first: i as u32,
                len: 1,
                dims: Vec::new(),
            });
            i += run;
        }
        Arrays { variables, time_value_reference: vars.len() as u32, of_scalar }
    }

    /// The array variable with FMI 3 value reference `vr` (None for `time` and unknown ones).
    pub fn get(&self, vr: u32) -> Option<&ArrayVariable> {
        let a = &self.variables[*self.of_scalar.get(vr as usize)?];
        (a.value_reference == vr).then_some(a)
    }

    /// The array variable holding scalar value reference `scalar`.
    pub fn containing(&self, scalar: u32) -> Option<&ArrayVariable> {
        self.of_scalar.get(scalar as usize).map(|&a| &self.variables[a])
    }

    /// The elements of the FMI 3 value references `vrs`, concatenated; an error names an
    /// unknown reference.
    pub fn expand(&self, vrs: &[u32]) -> Result<Vec<Element>, String> {
        let mut out = Vec::new();
        for &vr in vrs {
            if vr == self.time_value_reference {
                out.push(Element::Time);
                continue;
            }
            let a = self.get(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
            out.extend((a.first..a.first + a.len as u32).map(Element::Scalar));
        }
        Ok(out)
    }

    /// The scalar value references of `vrs` (an error for `time` or an unknown reference),
    /// checking that they hold `n_values` elements in all.
    pub fn scalars(&self, vrs: &[u32], n_values: usize) -> Result<Vec<u32>, String> {
        let elements = self.expand(vrs)?;
        if elements.len() != n_values {
            return Err(format!("nValues = {n_values}, but the value references hold {} values", elements.len()));
        }
        elements
            .into_iter()
            .map(|e| match e {
                Element::Scalar(s) => Ok(s),
                Element::Time => Err("time is the independent variable: not allowed here".to_string()),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_split_into_base_and_index() {
        assert_eq!(split("p_f[3]"), ("p_f".into(), Some(vec![3])));
        assert_eq!(split("marker[2].rotation[1,3]"), ("marker[2].rotation".into(), Some(vec![1, 3])));
        assert_eq!(split("der(z[2])"), ("der(z)".into(), Some(vec![2])));
        assert_eq!(split("solver.step"), ("solver.step".into(), None));
        assert_eq!(split("a[0]"), ("a[0]".into(), None));
        assert_eq!(row_major(&[2, 2]), vec![vec![1, 1], vec![1, 2], vec![2, 1], vec![2, 2]]);
    }
}
