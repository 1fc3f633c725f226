//! A list of implementations by name — the built-in ones, then any added at run time by a
//! program embedding the library (or a test) — as the planners, the norms' rules and their
//! scene data are registered.

use std::sync::RwLock;

/// The built-in items (a `fn`, so that the list can be a `static`'s) and those added since.
pub struct Registry<T: ?Sized + 'static> {
    builtin: fn() -> &'static [&'static T],
    extra: RwLock<Vec<&'static T>>,
}

impl<T: ?Sized + Sync + 'static> Registry<T> {
    pub const fn new(builtin: fn() -> &'static [&'static T]) -> Self {
        Registry {
            builtin,
            extra: RwLock::new(Vec::new()),
        }
    }

    /// Every item: the built-in ones in their order, then those added, in the order added.
    pub fn all(&self) -> Vec<&'static T> {
        let extra = self.extra.read().unwrap_or_else(|p| p.into_inner());
        (self.builtin)()
            .iter()
            .copied()
            .chain(extra.iter().copied())
            .collect()
    }

    /// The first item `is` picks (the built-in ones are looked through without a lock).
    pub fn find(&self, is: impl Fn(&T) -> bool) -> Option<&'static T> {
        if let Some(t) = (self.builtin)().iter().copied().find(|t| is(t)) {
            return Some(t);
        }
        let extra = self.extra.read().unwrap_or_else(|p| p.into_inner());
        extra.iter().copied().find(|t| is(t))
    }

    /// Adds `item` after the others, unless one of them has its `key` (an error saying so).
    pub fn add(&self, item: &'static T, key: impl Fn(&T) -> &str) -> Result<(), String> {
        let mut extra = self.extra.write().unwrap_or_else(|p| p.into_inner());
        let name = key(item);
        if (self.builtin)()
            .iter()
            .chain(extra.iter())
            .any(|t| key(t) == name)
        {
            return Err(format!("{name:?} is registered already"));
        }
        extra.push(item);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Registry;

    fn builtin() -> &'static [&'static str] {
        &["a", "b"]
    }

    #[test]
    fn built_in_items_come_first_then_added_ones_and_a_name_is_taken_once() {
        let r: Registry<str> = Registry::new(builtin);
        assert_eq!(r.all(), ["a", "b"]);
        r.add("c", |s| s).unwrap();
        assert_eq!(r.all(), ["a", "b", "c"]);
        assert_eq!(r.find(|s| s == "c"), Some("c"));
        assert_eq!(r.find(|s| s == "z"), None);
        assert!(r.add("a", |s| s).is_err());
        assert!(r.add("c", |s| s).is_err());
        assert_eq!(r.all().len(), 3);
    }
}
