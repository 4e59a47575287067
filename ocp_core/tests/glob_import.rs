//! A glob import of the crate leaves other traits' `as_any` alone: the blanket supertrait of the
//! models (`downcast::AsAnyMut`) is not at the root, so `boxed.as_any()` still reaches the boxed
//! value's own method (before, it resolved to the `Box` itself and every downcast failed).
#[allow(unused_imports)]
use ocp_core::*;
use std::any::Any;

trait Named {
    fn as_any(&self) -> &dyn Any;
}

struct Log(u32);

impl Named for Log {
    fn as_any(&self) -> &dyn Any {
        self
    }
}

#[test]
fn a_boxed_trait_object_downcasts_to_its_value_under_a_glob_import() {
    let boxed: Box<dyn Named> = Box::new(Log(7));
    assert_eq!(boxed.as_any().downcast_ref::<Log>().map(|l| l.0), Some(7));
}
