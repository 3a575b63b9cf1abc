//! The read-only fields of the binding's classes, written once.
//!
//! [`py_getters!`] writes a class's `#[pymethods]` block from one list of getters
//! (`name: Type = expression`), [`py_record!`] declares a frozen result class from its list of
//! fields (PyO3's `get_all`). Both also give the class the private class attribute `_fields`:
//! the `(name, type)` of every getter in order, the type spelled as the stub spells it (from the
//! Rust type, by [`StubType`]). `python -m flexlv._stubgen` writes the properties of these
//! classes in `python/flexlv/_core.pyi` from `_fields` (`--check`: that the stub agrees).
use numpy::{Complex64, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

/// The Python type of a Rust value crossing the boundary, as the stub writes it.
pub(crate) trait StubType {
    fn stub() -> String;
}

macro_rules! stub_as {
    ($($t:ty => $s:expr),* $(,)?) => {
        $(impl StubType for $t {
            fn stub() -> String {
                $s.to_string()
            }
        })*
    };
}
stub_as!(
    f64 => "float", bool => "bool", usize => "int", u64 => "int", u32 => "int", i64 => "int",
    &str => "str", String => "str",
);

/// numpy's scalar type of an array element (`np.float64`).
pub(crate) trait StubDtype {
    const NAME: &'static str;
}
macro_rules! dtype_as {
    ($($t:ty => $s:expr),* $(,)?) => {
        $(impl StubDtype for $t {
            const NAME: &'static str = $s;
        })*
    };
}
dtype_as!(
    f64 => "np.float64", bool => "np.bool_", i8 => "np.int8", i16 => "np.int16",
    i64 => "np.int64", u32 => "np.uint32", Complex64 => "np.complex128",
);

fn ndarray<T: StubDtype>() -> String {
    format!("NDArray[{}]", T::NAME)
}

impl<T: StubType> StubType for Option<T> {
    fn stub() -> String {
        format!("{} | None", T::stub())
    }
}
impl<T: StubType> StubType for Vec<T> {
    fn stub() -> String {
        format!("list[{}]", T::stub())
    }
}
impl<T: StubType, const N: usize> StubType for [T; N] {
    fn stub() -> String {
        format!("tuple[{}]", vec![T::stub(); N].join(", "))
    }
}
impl<A: StubType, B: StubType> StubType for (A, B) {
    fn stub() -> String {
        format!("tuple[{}, {}]", A::stub(), B::stub())
    }
}
impl<A: StubType, B: StubType, C: StubType> StubType for (A, B, C) {
    fn stub() -> String {
        format!("tuple[{}, {}, {}]", A::stub(), B::stub(), C::stub())
    }
}
impl<T: StubType, E> StubType for Result<T, E> {
    fn stub() -> String {
        T::stub()
    }
}
impl<T: StubType> StubType for Bound<'_, T> {
    fn stub() -> String {
        T::stub()
    }
}
impl<T: StubType> StubType for Py<T> {
    fn stub() -> String {
        T::stub()
    }
}
impl<T: StubDtype + numpy::Element> StubType for PyArray1<T> {
    fn stub() -> String {
        ndarray::<T>()
    }
}
impl<T: StubDtype + numpy::Element> StubType for PyArray2<T> {
    fn stub() -> String {
        ndarray::<T>()
    }
}
impl<T: StubDtype + numpy::Element> StubType for PyArray3<T> {
    fn stub() -> String {
        ndarray::<T>()
    }
}

/// The `#[pymethods]` block of `$class` (Python name `$name`): a getter for every
/// `name: Type = body` of the list (its doc comments kept), the class attribute `_fields`, and
/// the other methods as written after the list.
///
/// ```ignore
/// py_getters! {
///     PyFlightPlant as "FlightPlant" (self, py) {
///         /// m + Σ m_k, kg.
///         total_mass: f64 = self.inner.total_mass;
///     }
///     fn __repr__(&self) -> String { … }
/// }
/// ```
macro_rules! py_getters {
    (
        $class:ident as $name:literal ($s:ident, $py:ident) {
            $( $(#[$doc:meta])* $field:ident : $ty:ty = $body:expr; )*
        }
        $($rest:tt)*
    ) => {
        #[pymethods]
        impl $class {
            $(
                $(#[$doc])*
                #[getter]
                #[allow(unused_variables)]
                fn $field<'py>(&$s, $py: Python<'py>) -> $ty {
                    $body
                }
            )*
            /// The getters' `(name, stub type)` in order (`python -m flexlv._stubgen`).
            #[classattr]
            fn _fields() -> Vec<(&'static str, String)> {
                vec![$((stringify!($field), {
                    // `'py` names the lifetime the getter's type may mention
                    #[allow(clippy::extra_unused_lifetimes)]
                    fn stub<'py>() -> String {
                        <$ty as $crate::bind::fields::StubType>::stub()
                    }
                    stub()
                })),*]
            }
            $($rest)*
        }
        impl $crate::bind::fields::StubType for $class {
            fn stub() -> String {
                $name.to_string()
            }
        }
    };
}

/// A frozen result class `$class` (Python name `$name`) with the read-only fields of the list
/// (PyO3's `get_all`), the class attribute `_fields` and the methods written after the list.
macro_rules! py_record {
    (
        $(#[$meta:meta])*
        pub struct $class:ident as $name:literal {
            $( $(#[$doc:meta])* $field:ident : $ty:ty, )*
        }
        $($rest:tt)*
    ) => {
        $(#[$meta])*
        #[pyclass(name = $name, module = "flexlv._core", frozen, get_all)]
        pub struct $class {
            $( $(#[$doc])* $field: $ty, )*
        }
        #[pymethods]
        impl $class {
            /// The fields' `(name, stub type)` in order (`python -m flexlv._stubgen`).
            #[classattr]
            fn _fields() -> Vec<(&'static str, String)> {
                vec![$((stringify!($field), <$ty as $crate::bind::fields::StubType>::stub())),*]
            }
            $($rest)*
        }
        impl $crate::bind::fields::StubType for $class {
            fn stub() -> String {
                $name.to_string()
            }
        }
    };
}

pub(crate) use {py_getters, py_record};
