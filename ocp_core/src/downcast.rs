//! The concrete type behind a `dyn` model, for updating a model in place between solves
//! ([`crate::ShootingProblem::update_model`]) while evaluation reads a plain value, without a lock.

use crate::error::{Location, OcpError, Result};
use std::any::Any;
use std::sync::Arc;

/// Access to a model as [`Any`]; implemented for every `'static` type, so a model never
/// implements it by hand. A supertrait of [`crate::ActionModel`], [`crate::ParametricActionModel`]
/// and [`crate::ParametricCost`].
///
/// Not re-exported at the crate root, and its methods carry the word `model`: since every type
/// implements it, a glob import of it would make `boxed.as_any()` (e.g. on a `Box<dyn Callback>`,
/// whose trait has its own `as_any`) resolve to the box itself.
pub trait AsAnyMut {
    /// The model as [`Any`] (for a checked downcast).
    fn as_any_model(&self) -> &dyn Any;
    /// The model as mutable [`Any`] (for a checked downcast).
    fn as_any_model_mut(&mut self) -> &mut dyn Any;
}

impl<T: Any> AsAnyMut for T {
    fn as_any_model(&self) -> &dyn Any {
        self
    }
    fn as_any_model_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// Runs `f` on the model behind `arc` as an `M`, in place: [`OcpError::ModelType`] (naming
/// `location` and `name`, the model's name) when it is another type, [`OcpError::SharedModel`]
/// when another `Arc` holds it.
pub(crate) fn update_in_place<T, M, R>(
    arc: &mut Arc<T>,
    location: Location,
    name: impl FnOnce(&T) -> String,
    f: impl FnOnce(&mut M) -> R,
) -> Result<R>
where
    T: ?Sized + AsAnyMut,
    M: Any,
{
    if !AsAnyMut::as_any_model(&**arc).is::<M>() {
        let found = name(arc);
        return Err(OcpError::ModelType { location, expected: std::any::type_name::<M>(), found });
    }
    let Some(model) = Arc::get_mut(arc) else {
        return Err(OcpError::SharedModel { location });
    };
    match AsAnyMut::as_any_model_mut(model).downcast_mut::<M>() {
        Some(m) => Ok(f(m)),
        None => Err(OcpError::ModelType { location, expected: std::any::type_name::<M>(), found: String::new() }),
    }
}
