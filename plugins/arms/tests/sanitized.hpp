// GRASPFLOW_SANITIZED: defined in the ASan and TSan builds, where the arms' randomised tests draw
// fewer cases (the code runs 10-50x slower at -O0 under the sanitizers; the Release stage runs
// the full counts).
#pragma once

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GRASPFLOW_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define GRASPFLOW_SANITIZED 1
#endif
#endif
