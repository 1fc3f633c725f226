//! Who may change what others get: every mutating route (train, cancel, promote, delete) takes
//! an `Admin` extractor. With `--admin-token` set, a request needs `Authorization: Bearer
//! <token>` (compared in constant time); without one, only loopback clients may write.
//! Planning and reads stay open, but for the list of training jobs, which hands out every job's id.

use std::net::SocketAddr;

use axum::extract::{ConnectInfo, FromRequestParts};
use axum::http::request::Parts;
use axum::http::{StatusCode, header};
use subtle::ConstantTimeEq;

use super::AppState;
use super::error::ApiError;

/// The answers of the `Admin` check, for each mutating route's OpenAPI responses.
#[derive(utoipa::IntoResponses)]
#[allow(dead_code)] // only its OpenAPI description is used
pub enum AuthProblems {
    /// A token is configured and the request has none, or a wrong one.
    #[response(status = 401, content_type = "application/problem+json")]
    Unauthorized(super::error::Problem),
    /// No token is configured and the client is not on loopback.
    #[response(status = 403, content_type = "application/problem+json")]
    Forbidden(super::error::Problem),
}

/// Proof that the request may mutate shared state.
#[derive(Debug, Clone, Copy)]
pub struct Admin;

fn bearer(parts: &Parts) -> Option<&str> {
    let v = parts.headers.get(header::AUTHORIZATION)?.to_str().ok()?;
    let (scheme, token) = v.split_once(' ')?;
    scheme
        .eq_ignore_ascii_case("bearer")
        .then_some(token.trim())
}

impl FromRequestParts<AppState> for Admin {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, st: &AppState) -> Result<Self, ApiError> {
        match &st.config.admin_token {
            Some(token) => match bearer(parts) {
                // ct_eq compares every byte whatever the first difference (lengths leak, which
                // says nothing about the token's bytes)
                Some(given) if bool::from(given.as_bytes().ct_eq(token.as_bytes())) => Ok(Admin),
                Some(_) => Err(ApiError::unauthorized("the bearer token is not valid")),
                None => Err(ApiError::unauthorized(
                    "this route changes what other users get: send Authorization: Bearer <admin token>",
                )),
            },
            None => {
                // the accept loop's ConnectInfo (or a router test's MockConnectInfo); neither
                // means no known peer, which is not loopback
                let peer = ConnectInfo::<SocketAddr>::from_request_parts(parts, st)
                    .await
                    .ok()
                    .map(|c| c.0);
                // canonical: bound to [::], a local IPv4 client arrives as ::ffff:127.0.0.1,
                // which `is_loopback` of the IPv6 address says is not loopback
                match peer {
                    Some(addr) if addr.ip().to_canonical().is_loopback() => Ok(Admin),
                    _ => Err(ApiError::new(
                        StatusCode::FORBIDDEN,
                        "forbidden",
                        "Forbidden",
                        "this server has no admin token, so only clients on its own machine may change models and jobs; start it with --admin-token to allow authorised remote writes",
                    )),
                }
            }
        }
    }
}
