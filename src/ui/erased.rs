//! The page's effects and memos, made through one boxed closure type.
//!
//! `Effect::new` and `Memo::new` are generic over their closure, so each
//! call site compiles its own copy of the reactive machinery around it
//! (an effect's task and its run loop; a memo's compare-and-store
//! wrapper). Boxing the closure first leaves one copy per value type:
//! the page's effects all return `()`, and its memos share a few dozen
//! output types. The closure itself is called through its vtable, once
//! per run, which is nothing beside the work it does.

use leptos::prelude::*;

/// A memo's closure, boxed: the one closure type of every memo of a `T`.
type MemoFn<T> = Box<dyn Fn(Option<&T>) -> T + Send + Sync>;

/// An effect, as `Effect::new`: it runs once now and again whenever a
/// signal it read changes; it gets the value it returned last time.
pub fn effect<T: 'static>(f: impl FnMut(Option<T>) -> T + 'static) -> Effect<LocalStorage> {
    let f: Box<dyn FnMut(Option<T>) -> T> = Box::new(f);
    Effect::new(f)
}

/// A memo, as `Memo::new`: recomputed when a signal it read changes, and
/// telling its readers only when the new value differs from the old.
pub fn memo<T>(f: impl Fn(Option<&T>) -> T + Send + Sync + 'static) -> Memo<T>
where
    T: PartialEq + Send + Sync + 'static,
{
    let f: MemoFn<T> = Box::new(f);
    Memo::new(f)
}
