/* An LD_PRELOAD shim that lets can-utils' canplayer run on a kernel without SocketCAN (this
 * platform: no AF_CAN, no vcan). Only the kernel's part is faked: the PF_CAN raw socket becomes an
 * AF_UNIX datagram socket, setsockopt and bind on it succeed, SIOCGIFINDEX numbers the interfaces
 * it is asked about 1, 2, ..., and every frame canplayer sends with sendto() is appended to the
 * file named by CDHM_FAKE_CAN_OUT as "IFACE ID#DATA" (3 uppercase hex digits, uppercase hex
 * pairs). canplayer itself reads the log, parses every line (its sscanf and parse_canframe) and
 * maps the interfaces (vcan0=can0 ...): what the tests check it accepts. Test support only. */

#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <linux/can.h>
#include <net/if.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/types.h>

/* glibc declares bind() and sendto() with a transparent union for the address under _GNU_SOURCE
 * (which RTLD_NEXT needs): the definitions here must use the same type. */
#ifdef __USE_GNU
#define ADDRESS_OF(a) ((a).__sockaddr__)
#else
#define ADDRESS_OF(a) (a)
#endif

enum { kMaxInterfaces = 16 };
static int fake_fd = -1;
static char names[kMaxInterfaces][IFNAMSIZ];
static int interfaces = 0;

/* The next definition of `name` (libc's) into the function pointer `fn` (memcpy: ISO C has no
 * cast from an object pointer to a function pointer). */
#define NEXT(fn, name)                     \
  do {                                     \
    void* symbol = dlsym(RTLD_NEXT, name); \
    memcpy(&(fn), &symbol, sizeof(fn));    \
  } while (0)

int socket(int domain, int type, int protocol) {
  int (*real_socket)(int, int, int);
  NEXT(real_socket, "socket");
  if (domain == PF_CAN) {
    fake_fd = real_socket(AF_UNIX, SOCK_DGRAM, 0);
    return fake_fd;
  }
  return real_socket(domain, type, protocol);
}

int setsockopt(int fd, int level, int name, const void* value, socklen_t length) {
  int (*real_setsockopt)(int, int, int, const void*, socklen_t);
  NEXT(real_setsockopt, "setsockopt");
  if (fd >= 0 && fd == fake_fd) return 0;
  return real_setsockopt(fd, level, name, value, length);
}

int bind(int fd, __CONST_SOCKADDR_ARG address, socklen_t length) {
  int (*real_bind)(int, __CONST_SOCKADDR_ARG, socklen_t);
  NEXT(real_bind, "bind");
  if (fd >= 0 && fd == fake_fd) return 0;
  return real_bind(fd, address, length);
}

int ioctl(int fd, unsigned long request, ...) {
  va_list args;
  va_start(args, request);
  void* argument = va_arg(args, void*);
  va_end(args);
  int (*real_ioctl)(int, unsigned long, ...);
  NEXT(real_ioctl, "ioctl");
  if (fd >= 0 && fd == fake_fd && request == SIOCGIFINDEX) {
    struct ifreq* ifr = (struct ifreq*)argument;
    for (int i = 0; i < interfaces; ++i)
      if (strncmp(names[i], ifr->ifr_name, IFNAMSIZ) == 0) {
        ifr->ifr_ifindex = i + 1;
        return 0;
      }
    if (interfaces == kMaxInterfaces) {
      errno = ENODEV;
      return -1;
    }
    memcpy(names[interfaces], ifr->ifr_name, IFNAMSIZ);
    names[interfaces][IFNAMSIZ - 1] = '\0';
    ifr->ifr_ifindex = ++interfaces;
    return 0;
  }
  return real_ioctl(fd, request, argument);
}

ssize_t sendto(int fd, const void* buffer, size_t length, int flags, __CONST_SOCKADDR_ARG address,
               socklen_t address_length) {
  ssize_t (*real_sendto)(int, const void*, size_t, int, __CONST_SOCKADDR_ARG, socklen_t);
  NEXT(real_sendto, "sendto");
  if (fd < 0 || fd != fake_fd)
    return real_sendto(fd, buffer, length, flags, address, address_length);
  const struct can_frame* frame = (const struct can_frame*)buffer;
  const struct sockaddr_can* to = (const struct sockaddr_can*)ADDRESS_OF(address);
  const char* path = getenv("CDHM_FAKE_CAN_OUT");
  if (!path || length != sizeof(struct can_frame) || !to || to->can_ifindex < 1 ||
      to->can_ifindex > interfaces) {
    errno = EINVAL;
    return -1;
  }
  FILE* out = fopen(path, "a");
  if (!out) return -1;
  fprintf(out, "%s %03X#", names[to->can_ifindex - 1], (unsigned)(frame->can_id & CAN_SFF_MASK));
  for (int i = 0; i < frame->can_dlc && i < CAN_MAX_DLEN; ++i) fprintf(out, "%02X", frame->data[i]);
  fputc('\n', out);
  fclose(out);
  return (ssize_t)length;
}
