//! Per-object light selection (section 2.1): "lights can be enabled or
//! disabled on a per-object basis".
//!
//! A light lights an object when the object's name matches one of the
//! light's `include` globs, none of its `exclude` globs, and the light's
//! name matches none of the object's `ignore_lights` globs. Globs are
//! shell-style (`*`, `?`, `[abc]`, via the `glob` crate's `Pattern`); a
//! string that is not a valid glob is compared literally.

use crate::document::ObjectDesc;
use lightrig::LightDesc;

/// Whether `name` matches the shell-style glob `pattern` (`*`, `?`,
/// `[...]`); an invalid pattern matches only itself, literally.
#[must_use]
pub fn glob_matches(pattern: &str, name: &str) -> bool {
    match glob::Pattern::new(pattern) {
        Ok(p) => p.matches(name),
        Err(_) => pattern == name,
    }
}

/// Whether `pattern` is a valid glob; the error says why not.
pub fn check_glob(pattern: &str) -> Result<(), String> {
    glob::Pattern::new(pattern)
        .map(|_| ())
        .map_err(|e| e.msg.to_string())
}

/// Whether any of `patterns` matches `name`.
#[must_use]
pub fn any_matches(patterns: &[String], name: &str) -> bool {
    patterns.iter().any(|p| glob_matches(p, name))
}

/// Whether `light` lights `object` (see the module documentation). A
/// disabled light lights nothing.
#[must_use]
pub fn is_lit(light: &LightDesc, object: &ObjectDesc) -> bool {
    is_lit_by_names(
        &light.name,
        &light.include,
        &light.exclude,
        &object.name,
        &object.ignore_lights,
    ) && light.enabled
}

/// [`is_lit`] on the bare names and glob lists (for objects that are not
/// `[[object]]` tables, or before they exist).
#[must_use]
pub fn is_lit_by_names(
    light_name: &str,
    include: &[String],
    exclude: &[String],
    object_name: &str,
    ignore_lights: &[String],
) -> bool {
    any_matches(include, object_name)
        && !any_matches(exclude, object_name)
        && !any_matches(ignore_lights, light_name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn include_exclude_and_ignore() {
        let all = s(&["*"]);
        assert!(is_lit_by_names("key", &all, &[], "torus", &[]));
        assert!(!is_lit_by_names("key", &all, &s(&["tor*"]), "torus", &[]));
        assert!(!is_lit_by_names("key", &all, &[], "torus", &s(&["k?y"])));
        assert!(is_lit_by_names("fill", &all, &[], "torus", &s(&["k?y"])));
        assert!(!is_lit_by_names(
            "key",
            &s(&["cube", "cyl*"]),
            &[],
            "torus",
            &[]
        ));
        assert!(is_lit_by_names(
            "key",
            &s(&["cube", "cyl*"]),
            &[],
            "cylinder",
            &[]
        ));
        assert!(!is_lit_by_names("key", &[], &[], "cube", &[]));
    }

    #[test]
    fn invalid_globs_compare_literally() {
        assert!(check_glob("[abc").is_err());
        assert!(glob_matches("[abc", "[abc"));
        assert!(!glob_matches("[abc", "a"));
        assert!(check_glob("set_*").is_ok());
    }
}
